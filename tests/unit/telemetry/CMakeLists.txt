hexapod_add_test(NAME test_telemetry
  SOURCES test_file_format.cpp test_gaps.cpp test_disk_full.cpp
  LIBS hexapod::telemetry fastcdr
  LABELS unit)
target_compile_definitions(test_telemetry PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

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
# test_fuzz_reader.cpp reads through hexapod-log's own Recording (compiled in) and runs a few
# cases through the hexapod-log binary.
hexapod_add_test(NAME test_telemetry_dds
  SOURCES test_type_decoder.cpp test_type_idl.cpp test_fuzz_reader.cpp ${dectest_src}
    ${PROJECT_SOURCE_DIR}/tools/hexapod-log-src/recording.cpp
  LIBS hexapod::telemetry_dds hexapod::idl_types hexapod::cli fmt::fmt
  LABELS unit
  TIMEOUT 600)
target_include_directories(test_telemetry_dds PRIVATE ${dectest_gen} ${PROJECT_SOURCE_DIR}/tools/hexapod-log-src)
target_compile_definitions(test_telemetry_dds PRIVATE HEXAPOD_LOG_BIN="$<TARGET_FILE:hexapod-log>")
add_dependencies(test_telemetry_dds hexapod-log)

# hexapod-log's own logic (plot axes, units, names, the MCAP writer), compiled in from
# tools/hexapod-log-src.
set(hexapod_log_src ${PROJECT_SOURCE_DIR}/tools/hexapod-log-src)
hexapod_add_test(NAME test_telemetry_log
  SOURCES test_log_axes.cpp test_mcap_writer.cpp ${hexapod_log_src}/recording.cpp
    ${hexapod_log_src}/plot_time.cpp ${hexapod_log_src}/topics.cpp ${hexapod_log_src}/mcap_writer.cpp
  LIBS hexapod::telemetry_dds hexapod::idl_types hexapod::cli fmt::fmt ZLIB::ZLIB
  LABELS unit)
target_include_directories(test_telemetry_log PRIVATE ${hexapod_log_src})
