# One executable, one source file per subcommand; its libraries are listed next to it. A listed
# subcommand whose source is missing stops the configure.
add_executable(hexapod-bench main.cpp)
target_include_directories(hexapod-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Each subcommand prints its figures as one JSON line through printResult() (main.cpp).
target_link_libraries(hexapod-bench PRIVATE nlohmann_json::nlohmann_json fmt::fmt)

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
# The machine-floor probe of `realtime` (tools/timer-probe, shared with hexapod-run).
target_link_libraries(hexapod-bench PRIVATE hexapod::timer_probe)
hexapod_bench_subcommand(trajectory.cpp HEXAPOD_BENCH_TRAJECTORY
  hexapod::kinematics hexapod::control hexapod::plant hexapod::tcs hexapod::config)
hexapod_bench_subcommand(recorder.cpp HEXAPOD_BENCH_RECORDER hexapod::telemetry hexapod::idl fastrtps)
