hexapod_add_test(NAME test_hexapodctl SOURCES test_args.cpp test_track_csv.cpp test_telescope_file.cpp
  test_print.cpp LIBS hexapodctl_cli)
target_compile_definitions(test_hexapodctl PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
