hexapod_add_test(NAME design_test
  SOURCES statics_test.cpp resolution_test.cpp joint_angles_test.cpp workspace_test.cpp
  LIBS hexapod::design)
