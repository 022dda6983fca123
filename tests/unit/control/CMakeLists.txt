hexapod_add_test(NAME test_control_pid SOURCES test_pid.cpp LIBS hexapod::control)
# The allocation-counting binary: the laws' update() and the rest of the 1 kHz path.
hexapod_add_test(NAME test_control_laws
  SOURCES test_controllers.cpp test_rt_allocations.cpp
  LIBS hexapod::control hexapod::plant hexapod::io hexapod::trajectory hexapod::test_allocation_counter)
hexapod_add_test(NAME test_control_service_logic
  SOURCES test_supervisor.cpp test_estimator.cpp test_loop_checks.cpp
  LIBS hexapod::control hexapod::plant)
hexapod_add_test(NAME test_control_friction_ff SOURCES test_friction_feed_forward.cpp
  LIBS hexapod::control hexapod::plant)
# The no-trip case runs 222k plant samples: ~30 s here, several minutes under ASan (tools/test).
hexapod_add_test(NAME test_control_cross_check SOURCES test_sensor_cross_check.cpp
  LIBS hexapod::control hexapod::plant hexapod::trajectory TIMEOUT 900)
# Issue 17's control math (live elevation, thermal correction, corrected conventional law),
# allocation-counted.
hexapod_add_test(NAME test_control_precision SOURCES test_precision_control.cpp
  LIBS hexapod::control hexapod::plant hexapod::tcs hexapod::test_allocation_counter)
