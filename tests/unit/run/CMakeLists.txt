hexapod_add_test(NAME test_run_text
  SOURCES test_live_status.cpp test_backoff.cpp test_clock_offsets.cpp
  LIBS hexapod_run_text)
# clock_offsets.hpp is header-only plain C++ (no DDS): its directory only, not hexapod::dds.
target_include_directories(test_run_text PRIVATE ${PROJECT_SOURCE_DIR}/common/dds/include)
