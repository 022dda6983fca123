hexapod_add_test(NAME test_trajectory SOURCES test_trajectory.cpp LIBS hexapod::trajectory)
hexapod_add_test(NAME test_user_frame SOURCES test_user_frame.cpp LIBS hexapod::trajectory)
hexapod_add_test(NAME test_planner SOURCES test_planner.cpp test_planner_track.cpp
  LIBS hexapod::trajectory hexapod::config)
target_compile_definitions(test_planner PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hexapod_add_test(NAME test_motion SOURCES test_motion.cpp LIBS hexapod::trajectory)
