# Integration tests: the real service processes with real DDS on loopback, each test on its
# own private domain id (160..169). Label `integration`. test_fuzz_loop.cpp (domain 168):
# garbage loop samples from a second writer (issue 13).
hexapod_add_test(NAME test_integration_loop
  SOURCES test_loop.cpp test_config_errors.cpp test_safe_state.cpp test_fuzz_loop.cpp
    test_actuator_fault.cpp
  LIBS hexapod::dds hexapod::kinematics
  LABELS integration
  TIMEOUT 180)
target_compile_definitions(test_integration_loop PRIVATE
  HEXAPOD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(test_integration_loop
  hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner)

# The sensor cross-check over the real topics (issue 13): a SimFault jump on sensor 3 in
# lockstep; domain 100.
hexapod_add_test(NAME test_integration_cross_check
  SOURCES test_cross_check.cpp
  LIBS hexapod::dds hexapod::kinematics
  LABELS integration
  TIMEOUT 180)
target_compile_definitions(test_integration_cross_check PRIVATE
  HEXAPOD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(test_integration_cross_check
  hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner)

# The TCS interface (issue 4) driven by hexapodctl processes and a fuzzer; domains 190..199.
hexapod_add_test(NAME test_integration_tcs
  SOURCES test_tcs_hexapodctl.cpp test_tcs_track.cpp test_tcs_fuzz.cpp
  LIBS hexapod::dds hexapod::kinematics fmt::fmt
  LABELS integration
  TIMEOUT 300)
target_compile_definitions(test_integration_tcs PRIVATE
  HEXAPOD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(test_integration_tcs hexapodctl
  hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner)

# Two hosts: network namespaces joined by a veth pair, deploy/qos/two_hosts.xml (UDP, discovery
# server, no multicast); tracker loop in one, planner + checker in the other. Needs root and
# `ip netns` (skipped otherwise, exit 77). Domain 171.
add_executable(two_hosts_dome two_hosts_dome.cpp)
target_link_libraries(two_hosts_dome PRIVATE hexapod::dds hexapod::kinematics fmt::fmt
  nlohmann_json::nlohmann_json)
set_target_properties(two_hosts_dome PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_compile_definitions(two_hosts_dome PRIVATE
  HEXAPOD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(two_hosts_dome
  hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner)
add_test(NAME two_hosts_loop
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts.sh ${PROJECT_BINARY_DIR}/bin
          ${PROJECT_SOURCE_DIR}/deploy $<TARGET_FILE:two_hosts_dome> 171)
# It failed at random until 2026-12-14 (6 of 7 runs: the dome side discovered nobody): the dome
# participants were created while their veth end was UP but not yet RUNNING, so Fast DDS
# announced 127.0.0.1 only. two_hosts.sh now waits for both ends to be RUNNING (the comment there
# says why). By hand: `bash tests/integration/two_hosts.sh build/bin deploy build/tests/two_hosts_dome 171`.
set_tests_properties(two_hosts_loop PROPERTIES LABELS "integration;netns" SKIP_RETURN_CODE 77 TIMEOUT 200)

# The command-line convention (hexapod::cli) of every service, hexapod-run and hexapod-bench:
# --help, --version, misspelt options, bad --domain values. No DDS participant is created.
hexapod_add_test(NAME test_integration_cli
  SOURCES test_cli.cpp
  LIBS fmt::fmt
  LABELS integration
  TIMEOUT 120)
target_compile_definitions(test_integration_cli PRIVATE
  HEXAPOD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(test_integration_cli hexapod-run hexapod-bench recorder
  hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner)

# `hexapodctl fault` end to end: the command's SimFault reaches hexapod_sim, checked on its
# SensorReadings/Truth (lockstep, domains 172-173).
hexapod_add_test(NAME test_integration_inject
  SOURCES test_fault_inject.cpp
  LIBS hexapod::dds hexapod::kinematics fmt::fmt
  LABELS integration
  TIMEOUT 120)
target_compile_definitions(test_integration_inject PRIVATE
  HEXAPOD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(test_integration_inject hexapodctl
  hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner)
