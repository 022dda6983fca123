# The simulated hexapod (rigid payload, actuators with series compliance, sensors, faults).
# Eigen + kinematics only.
add_library(hexapod_plant
  src/plant.cpp
  src/example.cpp
  src/brake_bound.cpp
  src/wind.cpp
)
add_library(hexapod::plant ALIAS hexapod_plant)
target_include_directories(hexapod_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexapod_plant PUBLIC hexapod::kinematics)
