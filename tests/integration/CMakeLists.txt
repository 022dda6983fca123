# Integration tests: the real service processes with real DDS on loopback, each test on its
# own private domain id (160..169). Label `integration`. test_fuzz_loop.cpp (domain 168):
# garbage loop samples from a second writer (issue 13).

# A test that starts the system's six service processes (and TOOLS, e.g. hexapodctl): label
# integration, the bin and deploy folders compiled in, built after what it starts.
function(hexapod_system_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;TOOLS" ${ARGN})
  hexapod_add_test(NAME ${T_NAME} SOURCES ${T_SOURCES} LIBS ${T_LIBS} LABELS integration
    TIMEOUT ${T_TIMEOUT})
  target_compile_definitions(${T_NAME} PRIVATE
    HEXAPOD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
    HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
  add_dependencies(${T_NAME} ${T_TOOLS}
    hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner)
endfunction()

hexapod_system_test(NAME test_integration_loop
  SOURCES test_loop.cpp test_config_errors.cpp test_safe_state.cpp test_fuzz_loop.cpp
    test_actuator_fault.cpp
  LIBS hexapod::dds hexapod::kinematics
  TIMEOUT 180)

# The sensor cross-check over the real topics (issue 13): a SimFault jump on sensor 3 in
# lockstep; domain 100.
hexapod_system_test(NAME test_integration_cross_check
  SOURCES test_cross_check.cpp
  LIBS hexapod::dds hexapod::kinematics
  TIMEOUT 180)

# The TCS interface (issue 4) driven by hexapodctl processes and a fuzzer; domains 190..199.
hexapod_system_test(NAME test_integration_tcs
  SOURCES test_tcs_hexapodctl.cpp test_tcs_track.cpp test_tcs_fuzz.cpp
  LIBS hexapod::dds hexapod::kinematics fmt::fmt
  TIMEOUT 300 TOOLS hexapodctl)

# Two hosts (ctest label two_hosts): the site deploy/site/example.pbtxt in two network
# namespaces joined by a veth pair, each host started by `hexapod-run --site ... --host NAME`
# (profiles generated from the site: discovery servers on both hosts, shared memory within,
# UDP across); two_hosts_check on the dome side commands, records, kills the controller, stops
# a discovery server and partitions the link for 2 s (two_hosts_check.cpp says what it checks).
# Needs root, `ip netns` and iptables (skipped otherwise, exit 77). Domain 101. By hand:
#   bash tests/integration/two_hosts_site.sh build/bin deploy/site/example.pbtxt build/tests/two_hosts_check 101
# hexapod-bench two-hosts runs the same script in real time and prints the checker's figures.
add_executable(two_hosts_check two_hosts_check.cpp)
target_link_libraries(two_hosts_check PRIVATE hexapod::dds hexapod::kinematics hexapod::timer_probe fmt::fmt
  nlohmann_json::nlohmann_json)
set_target_properties(two_hosts_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_compile_definitions(two_hosts_check PRIVATE
  HEXAPOD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(two_hosts_check hexapod-run hexapodctl recorder
  hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner)
add_test(NAME two_hosts_site
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts_site.sh ${PROJECT_BINARY_DIR}/bin
          ${PROJECT_SOURCE_DIR}/deploy/site/example.pbtxt $<TARGET_FILE:two_hosts_check> 101)
set_tests_properties(two_hosts_site PROPERTIES LABELS "integration;netns;two_hosts"
  SKIP_RETURN_CODE 77 TIMEOUT 200)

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
hexapod_system_test(NAME test_integration_inject
  SOURCES test_fault_inject.cpp
  LIBS hexapod::dds hexapod::kinematics fmt::fmt
  TIMEOUT 120 TOOLS hexapodctl)

# The telescope (issue 17): hexapodctl telescope play, the simulator's gravity, the controller's
# live feed-forward, the planner's compensation and an exposure, in lockstep; domain 210.
hexapod_system_test(NAME test_integration_telescope
  SOURCES test_telescope.cpp
  LIBS hexapod::dds hexapod::kinematics fmt::fmt
  TIMEOUT 180 TOOLS hexapodctl)
