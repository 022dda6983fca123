hexapod_add_test(NAME test_bench_probe SOURCES test_timer_probe.cpp LIBS hexapod::timer_probe)
