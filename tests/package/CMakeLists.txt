# The Debian package (docs/package.md), ctest label `package`: package_deb builds it (the
# `package` target: everything is built already when ctest runs, so this is CPack, ~35 s), then
# each test unpacks it into a scratch root of its own (dpkg-deb -x, ~1 s) and checks:
#   package_install  the layout, the conffiles, every service's --check-config on its installed
#                    config (relative paths resolved within /etc/hexapod), a broken config
#                    refused with exit 3, and hexapod-kin from /usr/bin
#   package_lintian  lintian: no error and no warning
#   package_units    systemd-analyze verify on every unit, clean (no output), ExecStart
#                    pointing into the scratch root
set(script ${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh)
set(deb ${PROJECT_BINARY_DIR}/hexapod_${PROJECT_VERSION}_amd64.deb)
add_test(NAME package_deb COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target package)
set_tests_properties(package_deb PROPERTIES LABELS package TIMEOUT 600 FIXTURES_SETUP hexapod_deb
  RUN_SERIAL TRUE)
foreach(check install lintian units)
  add_test(NAME package_${check} COMMAND ${script} ${check} ${deb})
  set_tests_properties(package_${check} PROPERTIES LABELS package TIMEOUT 300
    FIXTURES_REQUIRED hexapod_deb)
endforeach()
