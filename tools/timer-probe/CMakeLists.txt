# The machine's scheduling floor (a cyclictest-like timer probe), shared by hexapod-bench
# realtime (measured next to the loop) and hexapod-run (decides whether the demo can run in
# real time). It needs threads, SCHED_FIFO and CPU pinning from hexapod::dds, no DDS entity.
add_library(hexapod_timer_probe STATIC src/timer_probe.cpp)
add_library(hexapod::timer_probe ALIAS hexapod_timer_probe)
target_include_directories(hexapod_timer_probe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexapod_timer_probe PUBLIC hexapod::dds)
