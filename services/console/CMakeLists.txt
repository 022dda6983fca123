# hexapod-console: the operator console (README.md). HTTP + WebSocket from Boost.Beast
# (header-only, Debian's libboost-dev); JSON from nlohmann-json.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# The logic without DDS participants or sockets (frames, decimation, token, commands), the
# config loader and the recording browser's reads (hexapod_log_recording: hexapod-log's reader,
# tools/hexapod-log-src): unit-tested in tests/unit/console.
add_library(hexapod_console_core STATIC console_core.cpp console_config.cpp recordings.cpp
  console.proto)
add_library(hexapod::console_core ALIAS hexapod_console_core)
protobuf_generate(TARGET hexapod_console_core LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(hexapod_console_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hexapod_console_core PUBLIC hexapod::dds hexapod::config hexapod::trajectory
  hexapod::kinematics nlohmann_json::nlohmann_json PRIVATE hexapod_log_recording)
target_compile_definitions(hexapod_console_core PRIVATE
  HEXAPOD_CONSOLE_SOURCE_WWW="${CMAKE_CURRENT_SOURCE_DIR}/www")

add_executable(hexapod-console main.cpp console.cpp server.cpp)
target_link_libraries(hexapod-console PRIVATE hexapod::console_core hexapod_tcs_client
  hexapod::dds Boost::headers Threads::Threads spdlog::spdlog)
hexapod_cli_docs(hexapod-console)
# The page, with the package (docs/package.md): /usr/share/hexapod/console/www.
install(DIRECTORY www/ DESTINATION share/hexapod/console/www)
