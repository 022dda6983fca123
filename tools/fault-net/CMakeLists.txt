# hexapod-fault-probe: the measuring participant of tools/fault-net/run (network faults between
# two namespaces, the recorder's disk filling). The script `run` next to this file sets up the
# environment and starts the processes; the probe drives and measures.
add_executable(hexapod-fault-probe probe.cpp scenario.cpp)
target_link_libraries(hexapod-fault-probe PRIVATE hexapod::dds hexapod::cli hexapod::kinematics
  fmt::fmt nlohmann_json::nlohmann_json)
hexapod_cli_docs(hexapod-fault-probe)
