hexapod_add_test(NAME test_io SOURCES test_encoder.cpp test_actuator.cpp LIBS hexapod::io)
