# Trajectories: jerk-limited scalar profiles, straight-line and blended pose moves, the user
# frame, stream interpolation and the path check against the design limits. Eigen +
# kinematics + design only (no Protobuf: the geometry struct is the kinematics library's).
# The TCS state machine over these is common/tcs.
add_library(hexapod_trajectory
  src/scurve.cpp
  src/move.cpp
  src/user_frame.cpp
  src/motion.cpp
  src/blend.cpp
  src/design_model.cpp
  src/path_check.cpp
  src/tracker.cpp
)
add_library(hexapod::trajectory ALIAS hexapod_trajectory)
target_include_directories(hexapod_trajectory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexapod_trajectory PUBLIC hexapod::kinematics hexapod::design PRIVATE fmt::fmt)
