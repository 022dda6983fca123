hexapod_add_test(NAME test_run_text SOURCES test_live_status.cpp LIBS hexapod_run_text)
