# recorder: records every topic of the domain (README.md).
# The config schema and its loader, a library of their own for the unit tests.
add_library(hexapod_recorder_config STATIC recorder_config.cpp recorder_config.proto)
add_library(hexapod::recorder_config ALIAS hexapod_recorder_config)
protobuf_generate(TARGET hexapod_recorder_config LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(hexapod_recorder_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hexapod_recorder_config PUBLIC hexapod::dds hexapod::config hexapod::telemetry)
# The opt-in gettid cache (gettid_cache.hpp), also for its unit test.
add_library(hexapod_recorder_gettid STATIC gettid_cache.cpp)
add_library(hexapod::recorder_gettid ALIAS hexapod_recorder_gettid)
target_include_directories(hexapod_recorder_gettid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_recorder_gettid PUBLIC ${CMAKE_DL_LIBS})

add_executable(recorder main.cpp recorder.cpp listeners.cpp discovery.cpp writer_thread.cpp)
target_link_libraries(recorder PRIVATE hexapod::recorder_config hexapod::recorder_gettid hexapod::telemetry
  hexapod::telemetry_dds hexapod::idl_types hexapod::dds fastrtps spdlog::spdlog)
hexapod_cli_docs(recorder)
