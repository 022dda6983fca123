hexapod_add_test(NAME telemetry_unit_tests
  SOURCES test_file_format.cpp test_gaps.cpp test_decoder.cpp
  LIBS hexapod::telemetry fastcdr
  LABELS unit)
target_compile_definitions(telemetry_unit_tests PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The DDS side: types in recordings as Fast DDS TypeObjects, decoded through DynamicData.
# DecoderTest.idl holds the kinds the project's IDL does not use (generated here, with
# -typeobject, for these tests only).
set(dectest_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(dectest_src ${dectest_gen}/DecoderTest.cxx ${dectest_gen}/DecoderTestPubSubTypes.cxx
  ${dectest_gen}/DecoderTestTypeObject.cxx)
add_custom_command(
  OUTPUT ${dectest_src}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${dectest_gen}
  COMMAND ${FASTDDSGEN} -typeobject -replace -d ${dectest_gen} ${CMAKE_CURRENT_SOURCE_DIR}/DecoderTest.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/DecoderTest.idl
  COMMENT "fastddsgen -typeobject: DecoderTest.idl (decoder tests)"
  VERBATIM)
set_source_files_properties(${dectest_src} PROPERTIES COMPILE_OPTIONS "-Wno-unused-parameter;-Wno-pedantic")
hexapod_add_test(NAME telemetry_dds_unit_tests
  SOURCES test_type_decoder.cpp ${dectest_src}
  LIBS hexapod::telemetry_dds hexapod::idl_types
  LABELS unit)
target_include_directories(telemetry_dds_unit_tests PRIVATE ${dectest_gen})
