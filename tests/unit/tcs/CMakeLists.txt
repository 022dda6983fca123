hexapod_add_test(NAME test_tcs SOURCES test_planner.cpp test_planner_moves.cpp test_planner_track.cpp
  test_planner_plan.cpp test_planner_lost_tracker.cpp test_planner_compensation.cpp
  LIBS hexapod::tcs hexapod::config)
target_compile_definitions(test_tcs PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# trajectory_planner's control period, allocation-counted: its own binary, since the counter
# replaces the global operator new.
hexapod_add_test(NAME test_tcs_cycle SOURCES test_planner_cycle.cpp
  LIBS hexapod::tcs hexapod::config hexapod::test_allocation_counter)
target_compile_definitions(test_tcs_cycle PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hexapod_add_test(NAME test_tcs_compensation SOURCES test_compensation.cpp LIBS hexapod::tcs)
