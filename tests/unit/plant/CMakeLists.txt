hexapod_add_test(NAME test_plant SOURCES test_plant.cpp LIBS hexapod::plant)
