hexapod_add_test(NAME test_tcs SOURCES test_planner.cpp test_planner_moves.cpp test_planner_track.cpp
  test_planner_plan.cpp
  LIBS hexapod::tcs hexapod::config)
target_compile_definitions(test_tcs PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
