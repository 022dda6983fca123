# Each folder under tests/unit and tests/integration owns its CMakeLists.txt.
foreach(dir
    unit/support unit/cli unit/kinematics unit/design unit/config unit/control unit/trajectory unit/tcs unit/plant
    unit/telemetry unit/services unit/io unit/hexapodctl unit/bench unit/run unit/console integration integration/console integration/recorder
    faults package security precision)
  hexapod_add_subdirectory(tests/${dir})
endforeach()

# The layering check (cmake/HexapodLayering.cmake) on a project of its own: it must stop a
# configure whose math library reaches a forbidden one, and pass a clean one.
foreach(case bad bad_path clean)
  add_test(NAME layering_check_${case}
    COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/tests/cmake/layering
            -B ${CMAKE_CURRENT_BINARY_DIR}/layering_${case} -DCASE=${case}
            -DHEXAPOD_CMAKE_DIR=${PROJECT_SOURCE_DIR}/cmake)
  set_tests_properties(layering_check_${case} PROPERTIES LABELS unit TIMEOUT 60)
endforeach()
# CMake wraps long messages: any run of blanks may be a line break.
set(_ws "[ \n]+")
set_tests_properties(layering_check_bad PROPERTIES PASS_REGULAR_EXPRESSION
  "layering:${_ws}math${_ws}links${_ws}proto${_ws}\\(math${_ws}->${_ws}middle${_ws}->${_ws}proto\\)")
set_tests_properties(layering_check_bad_path PROPERTIES PASS_REGULAR_EXPRESSION
  "layering:${_ws}math${_ws}links${_ws}/usr/lib/libprotobuf.so${_ws}\\(math${_ws}->${_ws}middle${_ws}->")
set_tests_properties(layering_check_clean PROPERTIES PASS_REGULAR_EXPRESSION "layering check passed")
