hexapod_add_test(NAME test_cli SOURCES test_quantity.cpp test_app.cpp test_docs.cpp
  LIBS hexapod::cli)
