# systemd units (docs/package.md): one per service, generated at build time from
# hexapod-service.service.in and the service's deploy/services/<name>.pbtxt (LimitRTPRIO from
# common.realtime_priority, CPUAffinity from common.cpus) by hexapod-gen-unit; one target per
# role (which services run on which computer: the list below); the discovery server's unit.
# Written to build/systemd/; installed to /lib/systemd/system (cmake/HexapodPackage.cmake).
add_executable(hexapod-gen-unit gen_units.cpp)
target_link_libraries(hexapod-gen-unit PRIVATE hexapod::dds hexapod::config)  # service_common.pb.h, loadTextProtoPart

set(HEXAPOD_TRACKER_SERVICES hexapod_sim encoder_io state_estimator controller actuator_io)
set(HEXAPOD_DOME_SERVICES trajectory_planner recorder console)
set(HEXAPOD_LIBEXECDIR /usr/libexec/hexapod)
set(HEXAPOD_SYSCONFDIR /etc/hexapod)
set(dir ${PROJECT_BINARY_DIR}/systemd)
set(units ${dir}/hexapod-discovery.service)
configure_file(hexapod-discovery.service ${dir}/hexapod-discovery.service COPYONLY)

foreach(role tracker dome)
  string(TOUPPER ${role} ROLE_UPPER)
  set(members "")
  foreach(svc IN LISTS HEXAPOD_${ROLE_UPPER}_SERVICES)
    set(extra_args "")
    set(lines "")
    set(executable ${svc})
    if(svc STREQUAL "recorder")
      # Recordings under the package's state directory; its config's nice -10 needs the limit.
      set(extra_args " --output /var/lib/hexapod/recordings")
      set(lines "\\nLimitNICE=-10")
    elseif(svc STREQUAL "console")
      # hexapod-console: its page lists the recorder's files; the URL with the session token
      # goes to the journal and to /var/lib/hexapod/console.url (mode 0600, the hexapod user's).
      set(executable hexapod-console)
      set(extra_args " --log-dir /var/lib/hexapod --recordings /var/lib/hexapod/recordings")
    endif()
    set(out ${dir}/hexapod-${svc}.service)
    set(config ${PROJECT_SOURCE_DIR}/deploy/services/${svc}.pbtxt)
    add_custom_command(OUTPUT ${out}
      COMMAND hexapod-gen-unit --template ${CMAKE_CURRENT_SOURCE_DIR}/hexapod-service.service.in
              --config ${config} --service ${svc} --role ${role} --out ${out}
              --set LIBEXECDIR=${HEXAPOD_LIBEXECDIR} --set SYSCONFDIR=${HEXAPOD_SYSCONFDIR}
              --set "EXTRA_ARGS=${extra_args}" --set "SERVICE_LINES=${lines}"
              --set EXECUTABLE=${executable}
      DEPENDS hexapod-gen-unit ${CMAKE_CURRENT_SOURCE_DIR}/hexapod-service.service.in ${config}
      COMMENT "systemd unit hexapod-${svc}.service"
      VERBATIM)
    list(APPEND units ${out})
    string(APPEND members " hexapod-${svc}.service")
  endforeach()
  string(STRIP "${members}" MEMBERS)
  string(REPLACE ";" ", " MEMBERS_TEXT "${HEXAPOD_${ROLE_UPPER}_SERVICES}")
  set(ROLE ${role})
  configure_file(hexapod-role.target.in ${dir}/hexapod-${role}.target @ONLY)
  list(APPEND units ${dir}/hexapod-${role}.target)
endforeach()
add_custom_target(hexapod-units ALL DEPENDS ${units})
set(HEXAPOD_SYSTEMD_UNITS ${units} CACHE INTERNAL "the units the package installs")
set(HEXAPOD_SERVICE_NAMES ${HEXAPOD_TRACKER_SERVICES} ${HEXAPOD_DOME_SERVICES} CACHE INTERNAL "")
