# The per-sample logic, without DDS: unit-tested (allocation-free) in tests/unit/services.
add_library(hexapod_encoder_io_cycle STATIC encoder_cycle.cpp)
add_library(hexapod::encoder_io_cycle ALIAS hexapod_encoder_io_cycle)
target_link_libraries(hexapod_encoder_io_cycle PUBLIC hexapod::io hexapod::idl fmt::fmt)
# health_status.hpp only (header-only, no DDS), not the whole of hexapod::dds.
target_include_directories(hexapod_encoder_io_cycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/common/dds/include)

add_executable(encoder_io main.cpp encoder_io.cpp encoder_driver.cpp encoder_io.proto)
protobuf_generate(TARGET encoder_io LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(encoder_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(encoder_io PRIVATE hexapod_encoder_io_cycle hexapod::dds hexapod::config hexapod::io)
hexapod_cli_docs(encoder_io)
