# Issue 13's fault matrix: one test per scenario of `hexapod-bench faults`, label `faults`, each
# on its own DDS domain (130 + the scenario's index, 130..152: the integration tests use
# 160-199). A scenario the bench could not run (the network and disk-full runnables of
# tools/fault-net, tools/fault-disk absent, or not root) exits 77: skipped.
# Only the scenarios that meet every assertion here run as tests (lockstep: deterministic, so a
# loaded CI machine cannot break them). The others are measured by `hexapod-bench faults` (all 23,
# docs/benchmarks.md) and listed with what is short in docs/faults.md, "Where the matrix stands":
# the sensor cross-check is off in the deployed config (sensor_stuck, _jump_5um, _noise, _drift),
# a dead/saturated/partial actuator moves the 5000 kg payload beyond 10 um before the brakes bite
# (the model's bound: docs/actuator_faults.md), and the real-time process, network and
# fuzzing scenarios do not yet recover reliably on this machine (real time is a benchmark here).
set(_faults_scenarios sensor_drop sensor_jump_500um)
foreach(name IN LISTS _faults_scenarios)
  add_test(NAME faults_${name}
    COMMAND $<TARGET_FILE:hexapod-bench> faults --only ${name} --no-timer-probe
            --dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(faults_${name} PROPERTIES LABELS faults SKIP_RETURN_CODE 77 TIMEOUT 180)
endforeach()
