# DDS plumbing shared by every service and tool: participant from an XML profile, typed
# writer/reader helpers, clocks, signals, logging, the common service lifecycle + Health, and
# the process launcher / topic monitor used by hexapod-run, hexapod-bench and the
# integration tests. Math stays in the other common/ libraries.
add_library(hexapod_dds
  src/node.cpp
  src/cpu.cpp
  src/clock.cpp
  src/signals.cpp
  src/logging.cpp
  src/service.cpp
  src/launcher.cpp
  src/monitor.cpp
  src/systemd.cpp
  src/peer_identity.cpp
  proto/service_common.proto
)
add_library(hexapod::dds ALIAS hexapod_dds)
protobuf_generate(TARGET hexapod_dds LANGUAGE cpp APPEND_PATH)
target_include_directories(hexapod_dds PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hexapod_dds PUBLIC hexapod::idl hexapod::config hexapod::cli hexapod::security spdlog::spdlog
  protobuf::libprotobuf)
# sd_notify for the services' Type=notify units (systemd.hpp); libsystemd-dev (tools/setup).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_link_libraries(hexapod_dds PRIVATE PkgConfig::LIBSYSTEMD)
# Where the launcher finds deploy/ (configs, QoS profiles) when not told otherwise.
target_compile_definitions(hexapod_dds PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Import path for services' config schemas that embed hexapod.config.ServiceCommon.
set(HEXAPOD_DDS_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/proto CACHE INTERNAL "")
