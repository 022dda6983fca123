hexapod_add_test(NAME test_trajectory SOURCES test_trajectory.cpp LIBS hexapod::trajectory)
hexapod_add_test(NAME test_user_frame SOURCES test_user_frame.cpp LIBS hexapod::trajectory)
hexapod_add_test(NAME test_motion SOURCES test_motion.cpp LIBS hexapod::trajectory)
