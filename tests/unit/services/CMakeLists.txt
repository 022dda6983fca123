# Services' code that needs no running system: the recorder's config loader (fixtures/: broken
# files, each with the exact error it must give) and its opt-in gettid cache.
hexapod_add_test(NAME test_services_recorder
  SOURCES test_recorder_config.cpp test_gettid_cache.cpp
  LIBS hexapod::recorder_config hexapod::recorder_gettid fastrtps)
target_compile_definitions(test_services_recorder PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The services' per-cycle logic (no DDS), run as one lockstep loop: allocation-free; the
# controller's setpoint carried to the state's sample.
hexapod_add_test(NAME test_services_cycles SOURCES test_cycle_allocations.cpp test_setpoint_alignment.cpp
  test_telescope_loop.cpp
  LIBS hexapod::encoder_io_cycle hexapod::state_estimator_cycle hexapod::controller_cycle
       hexapod::actuator_io_cycle hexapod::sim_cycle hexapod::test_allocation_counter)
# actuator_io's checks and fault latch with the plant and the controller in that loop.
hexapod_add_test(NAME test_services_actuator SOURCES test_actuator_faults.cpp test_controller_restart.cpp
  LIBS hexapod::encoder_io_cycle hexapod::state_estimator_cycle hexapod::controller_cycle
       hexapod::actuator_io_cycle hexapod::sim_cycle)
# The sd_notify messages of the services' Type=notify units (a socket stands in for systemd).
hexapod_add_test(NAME test_dds_systemd SOURCES test_systemd_notify.cpp LIBS hexapod::dds)
