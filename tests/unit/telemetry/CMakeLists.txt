hexapod_add_test(NAME telemetry_unit_tests
  SOURCES test_file_format.cpp test_gaps.cpp test_decoder.cpp
  LIBS hexapod::telemetry fastcdr
  LABELS unit)
target_compile_definitions(telemetry_unit_tests PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
