add_executable(controller main.cpp controller.cpp controller.proto)
protobuf_generate(TARGET controller LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(controller PRIVATE hexapod::dds hexapod::config hexapod::control)
