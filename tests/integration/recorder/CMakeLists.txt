# Recorder integration tests: the real recorder process and test publishers on private domain
# ids 220-227 (the faults tests use 130-152, the other integration tests 160-199: a recorder
# of another test on the same domain matches this test's publishers first), real DDS on
# loopback. The test type (RecTest.idl) is generated here with fastddsgen -typeobject (its
# writer announces the TypeObject); the recorder is not compiled with it.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(rectest_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
add_custom_command(
  OUTPUT ${rectest_gen}/RecTest.cxx ${rectest_gen}/RecTestPubSubTypes.cxx ${rectest_gen}/RecTestTypeObject.cxx
         ${rectest_gen}/RecTest.h ${rectest_gen}/RecTestPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${rectest_gen}
  COMMAND ${FASTDDSGEN} -typeobject -replace -d ${rectest_gen} ${CMAKE_CURRENT_SOURCE_DIR}/RecTest.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/RecTest.idl
  COMMENT "fastddsgen: RecTest.idl (recorder integration test type)"
  VERBATIM)
add_executable(rec_test_pub rec_test_pub.cpp ${rectest_gen}/RecTest.cxx ${rectest_gen}/RecTestPubSubTypes.cxx
  ${rectest_gen}/RecTestTypeObject.cxx)
target_include_directories(rec_test_pub PRIVATE ${rectest_gen})
target_link_libraries(rec_test_pub PRIVATE fastrtps fastcdr)
set_source_files_properties(${rectest_gen}/RecTest.cxx ${rectest_gen}/RecTestPubSubTypes.cxx ${rectest_gen}/RecTestTypeObject.cxx
  PROPERTIES COMPILE_OPTIONS "-Wno-unused-parameter;-Wno-pedantic")
set_target_properties(rec_test_pub PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

# Each scenario on its own domain id so they may run in parallel.
set(rectest_driver ${CMAKE_CURRENT_SOURCE_DIR}/recorder_test.py)
set(rectest_domain 220)
# mcap also needs node and npm (the registry or npm's cache): it installs the MCAP reader it
# checks with into <build>/npm (tests/integration/mcap).
foreach(scenario roundtrip kill9 corrupt diskfull unwritable python replay mcap)
  add_test(NAME recorder_${scenario}
    COMMAND /usr/bin/python3 ${rectest_driver} ${scenario} --build ${PROJECT_BINARY_DIR}
            --source ${PROJECT_SOURCE_DIR} --domain ${rectest_domain})
  set_tests_properties(recorder_${scenario} PROPERTIES LABELS integration TIMEOUT 180)
  math(EXPR rectest_domain "${rectest_domain} + 1")
endforeach()
