# Each folder under tests/unit and tests/integration owns its CMakeLists.txt.
foreach(dir
    unit/kinematics unit/design unit/config unit/control unit/trajectory unit/plant
    unit/telemetry unit/io unit/hexapodctl unit/bench integration integration/recorder)
  hexapod_add_subdirectory(tests/${dir})
endforeach()
