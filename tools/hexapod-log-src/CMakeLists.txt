# hexapod-log: info / topics / fields / export (CSV, JSON lines, MCAP) / plot / replay of
# recorder files (docs/telemetry.md).
# The recording reader (recording.hpp), also hexapod-console's (its page's recording browser).
add_library(hexapod_log_recording STATIC recording.cpp)
target_include_directories(hexapod_log_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_log_recording PUBLIC hexapod::telemetry hexapod::telemetry_dds
  PRIVATE fmt::fmt hexapod::cli)
add_executable(hexapod-log main.cpp info.cpp topics.cpp export.cpp export_mcap.cpp
  mcap_writer.cpp plot.cpp plot_time.cpp replay.cpp)
target_link_libraries(hexapod-log PRIVATE hexapod_log_recording hexapod::telemetry
  hexapod::telemetry_dds fastrtps fmt::fmt nlohmann_json::nlohmann_json ZLIB::ZLIB hexapod::cli)
target_compile_definitions(hexapod-log PRIVATE HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HEXAPOD_VERSION="${PROJECT_VERSION}")
hexapod_cli_docs(hexapod-log)
