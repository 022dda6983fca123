# The design paper's analyses (seed 001): resolution tables, joint angles, leg loads,
# stiffness, leg clearance and workspace envelope slices. Eigen + kinematics only.
add_library(hexapod_design
  src/model.cpp
  src/resolution.cpp
  src/joint_angles.cpp
  src/feasibility.cpp
  src/workspace.cpp
  src/loads.cpp
)
add_library(hexapod::design ALIAS hexapod_design)
target_include_directories(hexapod_design PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexapod_design PUBLIC hexapod::kinematics)
