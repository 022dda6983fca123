# The Debian package (docs/package.md, "Installing the package and running under systemd"):
# `cmake --build build --target package` writes build/hexapod_<version>_amd64.deb.
#   /usr/bin                  the tools (hexapod_cli_docs: hexapodctl, hexapod-kin, ...)
#   /usr/libexec/hexapod      the services (hexapod-run and the units start them from there)
#   /etc/hexapod              deploy/ (services/, qos/, geometry/, ...), discovery.env and
#                             security.env (the units' DDS-Security arguments):
#                             conffiles; the configs' relative paths resolve within it
#   /lib/systemd/system       the units (deploy/systemd)
#   /usr/share/doc/hexapod    copyright, changelog, docs/package.md
#   /usr/share/hexapod/console/www   hexapod-console's page (services/console/www)
# postinst creates the system user `hexapod` and /var/lib/hexapod (recordings). The project's
# libraries are static: nothing private to install; dependencies come from dpkg-shlibdeps.
set(HEXAPOD_MAINTAINER "hexapod maintainers <hexapod@example.org>")
set(pkg ${PROJECT_SOURCE_DIR}/packaging/debian)
set(stage ${PROJECT_BINARY_DIR}/packaging)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/ DESTINATION /etc/hexapod
  PATTERN systemd EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/discovery.env
              ${PROJECT_SOURCE_DIR}/deploy/systemd/security.env DESTINATION /etc/hexapod)
install(FILES ${HEXAPOD_SYSTEMD_UNITS} DESTINATION /lib/systemd/system)
# DDS-Security identities (docs/security.md): the tool, next to hexapod-run (its --secure uses
# it); the templates it signs are /etc/hexapod/security (deploy/security above).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/hexapod-pki DESTINATION bin)
# Its man page is written by hand (a script: no hexapod::cli to generate one).
add_custom_command(OUTPUT ${stage}/hexapod-pki.1.gz
  COMMAND gzip -9nc ${pkg}/hexapod-pki.1 > ${stage}/hexapod-pki.1.gz
  DEPENDS ${pkg}/hexapod-pki.1)
add_custom_target(hexapod-pki-man ALL DEPENDS ${stage}/hexapod-pki.1.gz)
install(FILES ${stage}/hexapod-pki.1.gz DESTINATION share/man/man1)
install(FILES ${pkg}/lintian-overrides DESTINATION share/lintian/overrides RENAME hexapod)

# Every file under /etc is a conffile (dpkg keeps the administrator's edits on upgrade).
file(GLOB_RECURSE etc_files RELATIVE ${PROJECT_SOURCE_DIR}/deploy ${PROJECT_SOURCE_DIR}/deploy/*)
list(FILTER etc_files EXCLUDE REGEX "^systemd/")
list(APPEND etc_files discovery.env security.env)
list(SORT etc_files)
list(TRANSFORM etc_files PREPEND /etc/hexapod/)
list(JOIN etc_files "\n" conffiles)
file(WRITE ${stage}/conffiles "${conffiles}\n")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/deploy)

configure_file(${pkg}/changelog.in ${stage}/changelog @ONLY)
add_custom_command(OUTPUT ${stage}/changelog.gz
  COMMAND gzip -9nkf ${stage}/changelog
  DEPENDS ${stage}/changelog VERBATIM)
add_custom_target(hexapod-package-docs ALL DEPENDS ${stage}/changelog.gz)
install(FILES ${pkg}/copyright ${stage}/changelog.gz DESTINATION share/doc/hexapod)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hexapod)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # hexapod_<version>_amd64.deb
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR})
set(CPACK_PACKAGE_CONTACT "${HEXAPOD_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${HEXAPOD_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "control system for telescope hexapods (Stewart platforms)")
# The extended description only (CPack puts the summary above it and indents each line).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "DDS (Fast DDS) services for a hexapod that positions a telescope's
secondary mirror: the real-time loop on the tracker computer (encoder_io,
state_estimator, controller, actuator_io and, in simulation, hexapod_sim)
and the trajectory planner and recorder on the dome computer, with
systemd units (Type=notify, watchdog) and one target per computer, and
the command-line tools hexapodctl, hexapod-run, hexapod-kin,
hexapod-design, hexapod-log and hexapod-bench.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Not found by shlibdeps: adduser (postinst) and the discovery server's executable.
# hexapod-console's page loads Debian's three.js and Chart.js from /usr/share/javascript.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser, fastdds-tools, openssl, libjs-three, libjs-chart.js")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${pkg}/postinst ${pkg}/postrm ${stage}/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
set(CPACK_STRIP_FILES TRUE)
include(CPack)
