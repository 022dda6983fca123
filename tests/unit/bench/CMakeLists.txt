hexapod_add_test(NAME test_bench_probe SOURCES test_timer_probe.cpp LIBS hexapod::timer_probe)
# hexapod-bench faults' measurement, without DDS processes (the header needs the IDL types).
hexapod_add_test(NAME test_bench_faults
  SOURCES test_fault_measure.cpp ${PROJECT_SOURCE_DIR}/tools/hexapod-bench/faults/measure.cpp
  LIBS hexapod::dds hexapod::plant fmt::fmt)
target_include_directories(test_bench_faults PRIVATE ${PROJECT_SOURCE_DIR}/tools/hexapod-bench/faults)
