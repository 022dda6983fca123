# Control laws: PID with anti-windup, the decoupled virtual-actuator law, the conventional
# baseline, lifecycle and safe state, the input supervision (arrival ages) of the controller
# service, the state estimator's pose trust decision and its sensor cross-check,
# the loop-sample checks (setpoint, platform state, sensor lengths). Eigen + kinematics only.
add_library(hexapod_control
  src/pid.cpp
  src/safety.cpp
  src/decoupled.cpp
  src/conventional.cpp
  src/supervisor.cpp
  src/estimator.cpp
  src/loop_checks.cpp
  src/sensor_cross_check.cpp
  src/telescope_follower.cpp
)
add_library(hexapod::control ALIAS hexapod_control)
target_include_directories(hexapod_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# fmt: the estimator's reason text, formatted into a fixed buffer at a change of reason.
find_package(fmt REQUIRED)
target_link_libraries(hexapod_control PUBLIC hexapod::kinematics PRIVATE fmt::fmt)
