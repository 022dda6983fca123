# The TCS state machine (hexapod::tcs::Planner; PlannerCycle: the planner service's period):
# commands in, acknowledgements, events, setpoints and status out, over the path math of
# hexapod::trajectory. No DDS, no Protobuf: services/trajectory_planner wires it to topics,
# hexapod-bench trajectory runs it in lockstep.
add_library(hexapod_tcs
  src/planner.cpp
  src/planner_commands.cpp
  src/planner_step.cpp
  src/planner_track.cpp
  src/planner_config.cpp
  src/command_log.cpp
  src/planner_cycle.cpp
  src/compensation.cpp
)
add_library(hexapod::tcs ALIAS hexapod_tcs)
target_include_directories(hexapod_tcs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# fmt stays PRIVATE: only the sources and the internal src/planner_impl.hpp use it.
target_link_libraries(hexapod_tcs PUBLIC hexapod::trajectory PRIVATE fmt::fmt)
