# Services' code that needs no running system: the recorder's config loader (fixtures/: broken
# files, each with the exact error it must give) and its opt-in gettid cache.
hexapod_add_test(NAME recorder_unit_tests
  SOURCES recorder_config_test.cpp gettid_cache_test.cpp
  LIBS hexapod::recorder_config hexapod::recorder_gettid fastrtps)
target_compile_definitions(recorder_unit_tests PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
