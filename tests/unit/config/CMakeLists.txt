hexapod_add_test(NAME config_test SOURCES config_test.cpp example_in_step_test.cpp LIBS hexapod::config)
target_compile_definitions(config_test PRIVATE
  HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
