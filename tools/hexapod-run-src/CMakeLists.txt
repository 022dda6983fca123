# hexapod-run: the launcher of the whole system (the README's main command uses it).
add_executable(hexapod-run main.cpp)
target_link_libraries(hexapod-run PRIVATE hexapod::dds hexapod::kinematics hexapod::timer_probe fmt::fmt)
