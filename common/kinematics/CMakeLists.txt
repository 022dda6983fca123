# Kinematics of both leg sets: poses, inverse and forward kinematics, Jacobians, wrench
# mapping, statics. Eigen only: no DDS, no Protobuf.
add_library(hexapod_kinematics
  src/pose.cpp
  src/geometry.cpp
  src/inverse.cpp
  src/solver_detail.cpp
  src/forward_similar.cpp
  src/forward_general.cpp
  src/validate.cpp
  src/wrench.cpp
  src/statics.cpp
  src/environment.cpp
)
add_library(hexapod::kinematics ALIAS hexapod_kinematics)
target_include_directories(hexapod_kinematics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexapod_kinematics PUBLIC Eigen3::Eigen)
