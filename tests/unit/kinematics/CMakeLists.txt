# Unit tests of common/kinematics and of the hexapod-kin request handlers (no processes).
hexapod_add_test(NAME test_kinematics
  SOURCES
    test_pose.cpp
    test_inverse.cpp
    test_forward_similar.cpp
    test_forward_general.cpp
    test_wrench.cpp
    test_validate.cpp
    test_hexapod_kin.cpp
  LIBS hexapod::kinematics hexapod_kin_tool
  LABELS unit)
