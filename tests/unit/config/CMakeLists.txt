hexapod_add_test(NAME test_config SOURCES test_config.cpp test_example_in_step.cpp LIBS hexapod::config)
target_compile_definitions(test_config PRIVATE
  HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The site description and the profiles derived from it (parsed with Fast DDS's XML parser: no
# participant is created).
hexapod_add_test(NAME test_config_site SOURCES test_site.cpp LIBS hexapod::config fastrtps)
target_compile_definitions(test_config_site PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
