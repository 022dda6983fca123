hexapod_add_test(NAME test_trajectory SOURCES test_trajectory.cpp LIBS hexapod::trajectory)
