# Issue 15's DDS-Security checks, label `security`: the identity files and their start-up check
# (test_security, no DDS) and small secure participants on domains 90-99 (test_security_dds).
# Both use one PKI made by make_pki.sh (tools/hexapod-pki, ~4 s of openssl) in the build tree,
# made by the first test process that needs it and remade when the tool, the templates or the
# script change (pki_fixture.hpp).
foreach(t test_security test_security_dds)
  if(t STREQUAL test_security)
    hexapod_add_test(NAME ${t} SOURCES test_identity.cpp LIBS hexapod::security LABELS security)
  else()
    hexapod_add_test(NAME ${t} SOURCES test_access.cpp LIBS hexapod::security hexapod::dds
      LABELS security TIMEOUT 60)
    target_compile_definitions(${t} PRIVATE HEXAPOD_PLANNER_BIN="$<TARGET_FILE:trajectory_planner>")
    add_dependencies(${t} trajectory_planner)
  endif()
  target_compile_definitions(${t} PRIVATE
    HEXAPOD_PKI_TOOL="${PROJECT_SOURCE_DIR}/tools/hexapod-pki"
    HEXAPOD_MAKE_PKI="${CMAKE_CURRENT_SOURCE_DIR}/make_pki.sh"
    HEXAPOD_TEST_PKI="${CMAKE_CURRENT_BINARY_DIR}/pki"
    HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The sign-vs-encrypt measurement of docs/security.md (not a test: ~30 s, run by hand on
# domains 95-98 under the integration lock).
add_executable(security-pingpong security_pingpong.cpp)
target_link_libraries(security-pingpong PRIVATE hexapod::security hexapod::dds hexapod::cli
  nlohmann_json::nlohmann_json)
set_target_properties(security-pingpong PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(security-pingpong PRIVATE
  HEXAPOD_PKI_TOOL="${PROJECT_SOURCE_DIR}/tools/hexapod-pki"
  HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Issue 15's check on a short run (~40 s, domain 98): hexapod-bench security and its goals that
# do not depend on timing (bench_security.sh). Real time: not beside the faults' real-time tests.
add_test(NAME bench_security
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_security.sh $<TARGET_FILE:hexapod-bench>
          ${CMAKE_CURRENT_BINARY_DIR}/bench_security)
set_tests_properties(bench_security PROPERTIES LABELS security TIMEOUT 120
  RESOURCE_LOCK hexapod_faults_realtime)
