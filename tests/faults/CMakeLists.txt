# Issue 13's fault matrix: one test per scenario (all 23) of `hexapod-bench faults`, label `faults`, each
# on its own DDS domain (130 + the scenario's index, 130..152: the integration tests use
# 160-199). What each asserts is the bench's verdict for that scenario (exit 0: detected, held,
# recorded, recovered; lockstep also within its detect_ms goal), the figures in its output:
# - lockstep (sensor, actuator): detection counted in simulated steps, deterministic whatever the
#   machine's load. The actuator scenarios' held asks the model's bound of the excursion before
#   the brakes bite for the case measured (plant::brakeBound, docs/actuator_faults.md), the
#   others 10 um / 10 urad.
# - real time (kill -9, SIGSTOP 100 ms): no assertion a 10-20 ms host stall can break: detect_ms
#   is reported, not asserted; a brake shorter than 10 ms is not a detection; held is the
#   amplifiers braked for 1 s, which a stall cannot undo; a latch before the injection or during
#   the recovery (a stall over 50 ms) is cleared once more, noted.
# - network and disk full (tools/fault-net/run): need root, ip netns, iptables, tmpfs; exit 77
#   (skipped) otherwise.
# sensor_stuck's detect_ms counts from the first step the fault shows in (its error past the
# cross-check's threshold: docs/faults.md), its note also from the injection.
# Cost: 10-25 s each (start-up ~6 s, the scenario, recovery, hexapod-log export).
# The sensor_jump_5um, _noise and _drift rows are caught by the sensor cross-check (deployed on).
set(_faults_lockstep sensor_stuck sensor_drop sensor_jump_500um sensor_jump_5um sensor_noise sensor_drift
    actuator_dead actuator_saturated actuator_partial fuzzed_loop_samples)
set(_faults_realtime kill_encoder_io kill_state_estimator kill_controller kill_actuator_io
    kill_hexapod_sim kill_trajectory_planner stop_state_estimator_100ms stop_controller_100ms
    stop_actuator_io_100ms)
set(_faults_root partition_tracker_dome loss_tracker_dome_20pct delay_tracker_dome_20ms
    recorder_disk_full)

foreach(name IN LISTS _faults_lockstep _faults_realtime _faults_root)
  add_test(NAME faults_${name}
    COMMAND $<TARGET_FILE:hexapod-bench> faults --only ${name} --no-timer-probe
            --dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(faults_${name} PROPERTIES LABELS faults SKIP_RETURN_CODE 77 TIMEOUT 180)
endforeach()
# Two real-time systems side by side on 2 cores stall each other past the loop's 50 ms latch:
# one at a time (next to a lockstep one).
foreach(name IN LISTS _faults_realtime _faults_root)
  set_tests_properties(faults_${name} PROPERTIES RESOURCE_LOCK hexapod_faults_realtime)
endforeach()
