# hexapod-run: the launcher of the whole system (the README's main command uses it).
# Its text (live line, summary outcome) is a library without DDS so tests/unit/run tests it.
add_library(hexapod_run_text STATIC live_status.cpp)
target_include_directories(hexapod_run_text PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_run_text PUBLIC fmt::fmt)

add_executable(hexapod-run main.cpp options.cpp live.cpp site_run.cpp security_run.cpp)
target_link_libraries(hexapod-run PRIVATE hexapod_run_text hexapod::dds hexapod::kinematics
  hexapod::timer_probe hexapod::config fmt::fmt)
target_link_libraries(hexapod-run PRIVATE hexapod::cli)
hexapod_cli_docs(hexapod-run)
# The operator console it starts beside the system (--console-port).
add_dependencies(hexapod-run hexapod-console)
