hexapod_add_test(NAME test_telemetry
  SOURCES test_file_format.cpp test_gaps.cpp test_decoder.cpp
  LIBS hexapod::telemetry fastcdr
  LABELS unit)
target_compile_definitions(test_telemetry PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
