# Issue 13's fault matrix: one test per scenario of `hexapod-bench faults`, label `faults`, each
# on its own DDS domain (130 + the scenario's index, 130..152: the integration tests use
# 160-199). A scenario the bench could not run (the network and disk-full runnables of
# tools/fault-net, tools/fault-disk absent, or not root) exits 77: skipped.
set(_faults_scenarios
  sensor_stuck sensor_drop sensor_jump_5um sensor_jump_500um sensor_noise sensor_drift
  actuator_dead actuator_saturated actuator_partial
  kill_encoder_io kill_state_estimator kill_controller kill_actuator_io kill_hexapod_sim
  kill_trajectory_planner
  stop_state_estimator_100ms stop_controller_100ms stop_actuator_io_100ms
  fuzzed_loop_samples
  partition_tracker_dome loss_tracker_dome_20pct delay_tracker_dome_20ms recorder_disk_full)
foreach(name IN LISTS _faults_scenarios)
  add_test(NAME faults_${name}
    COMMAND $<TARGET_FILE:hexapod-bench> faults --only ${name} --no-timer-probe
            --dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(faults_${name} PROPERTIES LABELS faults SKIP_RETURN_CODE 77 TIMEOUT 180)
endforeach()
