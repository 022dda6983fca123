# One executable, one source file per subcommand; its libraries are listed next to it. A listed
# subcommand whose source is missing stops the configure.
add_executable(hexapod-bench main.cpp)
target_include_directories(hexapod-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

function(hexapod_bench_subcommand file define)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
    message(FATAL_ERROR "hexapod-bench: subcommand source ${file} does not exist")
  endif()
  target_sources(hexapod-bench PRIVATE ${file})
  target_compile_definitions(hexapod-bench PRIVATE ${define})
  target_link_libraries(hexapod-bench PRIVATE ${ARGN})
endfunction()

hexapod_bench_subcommand(fk.cpp HEXAPOD_BENCH_FK hexapod::kinematics hexapod::config)
hexapod_bench_subcommand(closed_loop.cpp HEXAPOD_BENCH_CLOSED_LOOP
  hexapod::kinematics hexapod::control hexapod::plant hexapod::trajectory hexapod::config)
hexapod_bench_subcommand(realtime.cpp HEXAPOD_BENCH_REALTIME hexapod::dds hexapod::config)
# The machine-floor probe of `realtime`, a library of its own for its unit test.
add_library(hexapod_bench_probe STATIC timer_probe.cpp)
target_include_directories(hexapod_bench_probe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_bench_probe PUBLIC hexapod::dds)
target_link_libraries(hexapod-bench PRIVATE hexapod_bench_probe)
hexapod_bench_subcommand(trajectory.cpp HEXAPOD_BENCH_TRAJECTORY
  hexapod::kinematics hexapod::control hexapod::plant hexapod::trajectory hexapod::config)
hexapod_bench_subcommand(recorder.cpp HEXAPOD_BENCH_RECORDER hexapod::telemetry hexapod::idl fastrtps)
