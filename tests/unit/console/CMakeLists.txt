# hexapod-console's logic without DDS or sockets: frames from samples, decimation, the session
# token, the page's commands, the config's validation, the recording browser's refusals.
hexapod_add_test(NAME test_console SOURCES test_core.cpp test_config.cpp test_recordings.cpp
  LIBS hexapod::console_core)
target_compile_definitions(test_console PRIVATE
  HEXAPOD_DEPLOY_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/deploy")
