# The per-wake logic, without DDS: unit-tested (allocation-free) in tests/unit/services.
add_library(hexapod_controller_cycle STATIC controller_cycle.cpp)
add_library(hexapod::controller_cycle ALIAS hexapod_controller_cycle)
target_include_directories(hexapod_controller_cycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/common/dds/include)
target_link_libraries(hexapod_controller_cycle PUBLIC hexapod::control hexapod::idl PRIVATE fmt::fmt)

add_executable(controller main.cpp controller.cpp controller.proto)
protobuf_generate(TARGET controller LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(controller PRIVATE hexapod_controller_cycle hexapod::dds hexapod::config hexapod::control)
hexapod_cli_docs(controller)
