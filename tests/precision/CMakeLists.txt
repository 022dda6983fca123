# Issue 17: `hexapod-bench precision --short` (lockstep, the example geometry, short slew,
# ramp and wind profiles) exits 1 when any of the issue's goals is missed; it also writes the
# CSVs and figures of --plot (Debian's python3-matplotlib, tools/setup). docs/precision.md.
add_test(NAME precision_bench_short
  COMMAND $<TARGET_FILE:hexapod-bench> precision --short
          --plot ${CMAKE_CURRENT_BINARY_DIR}/plots
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(precision_bench_short PROPERTIES LABELS precision TIMEOUT 120)
