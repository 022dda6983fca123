# hexapod-log: info / export / plot / replay of recorder files (docs/telemetry.md).
add_executable(hexapod-log main.cpp recording.cpp info.cpp export.cpp plot.cpp replay.cpp)
target_link_libraries(hexapod-log PRIVATE hexapod::telemetry hexapod::telemetry_dds fastrtps fmt::fmt
  nlohmann_json::nlohmann_json)
target_compile_definitions(hexapod-log PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
