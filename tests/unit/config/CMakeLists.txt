hexapod_add_test(NAME test_config SOURCES test_config.cpp test_example_in_step.cpp LIBS hexapod::config)
target_compile_definitions(test_config PRIVATE
  HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
