hexapod_add_test(NAME test_hexapodctl SOURCES test_args.cpp test_track_csv.cpp test_print.cpp LIBS hexapodctl_cli)
