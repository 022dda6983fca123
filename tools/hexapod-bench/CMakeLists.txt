# One executable, one source file per subcommand; its libraries are listed next to it. A listed
# subcommand whose source is missing stops the configure.
add_executable(hexapod-bench main.cpp)
target_include_directories(hexapod-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Each subcommand prints its figures as one JSON line through printResult() (main.cpp).
target_link_libraries(hexapod-bench PRIVATE hexapod::cli nlohmann_json::nlohmann_json fmt::fmt)

# hexapod_bench_subcommand(file define [PIECES more.cpp ...] [LIBS lib ...])
function(hexapod_bench_subcommand file define)
  cmake_parse_arguments(B "" "" "PIECES;LIBS" ${ARGN})
  foreach(src IN ITEMS ${file} ${B_PIECES})
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      message(FATAL_ERROR "hexapod-bench: subcommand source ${src} does not exist")
    endif()
  endforeach()
  target_sources(hexapod-bench PRIVATE ${file} ${B_PIECES})
  target_compile_definitions(hexapod-bench PRIVATE ${define})
  target_link_libraries(hexapod-bench PRIVATE ${B_LIBS})
endfunction()

hexapod_bench_subcommand(fk.cpp HEXAPOD_BENCH_FK LIBS hexapod::kinematics hexapod::config)
hexapod_bench_subcommand(closed_loop.cpp HEXAPOD_BENCH_CLOSED_LOOP LIBS
  hexapod::kinematics hexapod::control hexapod::plant hexapod::trajectory hexapod::config)
hexapod_bench_subcommand(realtime.cpp HEXAPOD_BENCH_REALTIME LIBS hexapod::dds hexapod::config)
# The machine-floor probe of `realtime` (tools/timer-probe, shared with hexapod-run).
target_link_libraries(hexapod-bench PRIVATE hexapod::timer_probe)
hexapod_bench_subcommand(trajectory.cpp HEXAPOD_BENCH_TRAJECTORY PIECES trajectory_sim.cpp LIBS
  hexapod::kinematics hexapod::control hexapod::plant hexapod::tcs hexapod::config)
hexapod_bench_subcommand(recorder.cpp HEXAPOD_BENCH_RECORDER PIECES recorder_burst.cpp process.cpp
  LIBS hexapod::telemetry hexapod::idl fastrtps)
# Issue 17: slew, thermal ramp, wind, compensation, Cramer-Rao bound (docs/precision.md).
hexapod_bench_subcommand(precision.cpp HEXAPOD_BENCH_PRECISION LIBS
  hexapod::kinematics hexapod::control hexapod::plant hexapod::tcs hexapod::trajectory hexapod::config)
hexapod_cli_docs(hexapod-bench)
# Issue 13's fault matrix on the running system (faults/: runner, observer, measurement, fuzzer).
hexapod_bench_subcommand(faults/faults.cpp HEXAPOD_BENCH_FAULTS PIECES faults/scenarios.cpp
  faults/system.cpp faults/observer.cpp faults/measure.cpp faults/fuzz.cpp process.cpp
  LIBS hexapod::dds hexapod::config hexapod::plant hexapod::sim_config)
# Issue 14's two-host site (tests/integration/two_hosts_site.sh and its checker, root only).
hexapod_bench_subcommand(two_hosts.cpp HEXAPOD_BENCH_TWO_HOSTS)
# Issue 15: plain vs secure loop, a stranger, engineering and tcs, refused start-ups.
hexapod_bench_subcommand(security.cpp HEXAPOD_BENCH_SECURITY LIBS hexapod::dds hexapod::config)
target_compile_definitions(hexapod-bench PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HEXAPOD_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(hexapod-bench hexapod-console)  # realtime --console
