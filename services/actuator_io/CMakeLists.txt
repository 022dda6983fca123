# The per-command logic, without DDS: unit-tested (allocation-free) in tests/unit/services.
add_library(hexapod_actuator_io_cycle STATIC actuator_cycle.cpp)
add_library(hexapod::actuator_io_cycle ALIAS hexapod_actuator_io_cycle)
target_include_directories(hexapod_actuator_io_cycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/common/dds/include)
target_link_libraries(hexapod_actuator_io_cycle PUBLIC hexapod::io hexapod::idl)

add_executable(actuator_io main.cpp actuator_io.cpp actuator_driver.cpp actuator_io.proto)
protobuf_generate(TARGET actuator_io LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(actuator_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(actuator_io PRIVATE hexapod_actuator_io_cycle hexapod::dds hexapod::config hexapod::io)
hexapod_cli_docs(actuator_io)
