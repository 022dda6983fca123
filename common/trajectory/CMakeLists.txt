# Trajectories: jerk-limited scalar profiles and straight-line pose moves. Eigen + kinematics.
add_library(hexapod_trajectory
  src/scurve.cpp
  src/move.cpp
  src/user_frame.cpp
  src/motion.cpp
  src/blend.cpp
  src/design_model.cpp
  src/path_check.cpp
  src/tracker.cpp
  src/planner.cpp
  src/planner_config.cpp
  src/planner_track.cpp
)
add_library(hexapod::trajectory ALIAS hexapod_trajectory)
target_include_directories(hexapod_trajectory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexapod_trajectory PUBLIC hexapod::kinematics)
# The planner's path check uses the loaded geometry and the design limits.
target_link_libraries(hexapod_trajectory PUBLIC hexapod::config hexapod::design)
