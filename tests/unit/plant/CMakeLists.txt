hexapod_add_test(NAME test_plant SOURCES test_plant.cpp LIBS hexapod::plant)
hexapod_add_test(NAME test_plant_brake_bound SOURCES test_brake_bound.cpp LIBS hexapod::plant)
hexapod_add_test(NAME test_plant_environment SOURCES test_environment.cpp LIBS hexapod::plant)
