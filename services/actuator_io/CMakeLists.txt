add_executable(actuator_io main.cpp actuator_io.cpp actuator_driver.cpp actuator_io.proto)
protobuf_generate(TARGET actuator_io LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(actuator_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(actuator_io PRIVATE hexapod::dds hexapod::config hexapod::io)
