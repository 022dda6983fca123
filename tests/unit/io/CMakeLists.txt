hexapod_add_test(NAME test_io SOURCES test_encoder.cpp test_actuator.cpp test_actuator_health.cpp LIBS hexapod::io)
