hexapod_add_test(NAME test_timer_probe SOURCES test_timer_probe.cpp LIBS hexapod::timer_probe)
