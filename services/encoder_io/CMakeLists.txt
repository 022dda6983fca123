add_executable(encoder_io main.cpp encoder_io.cpp encoder_driver.cpp encoder_io.proto)
protobuf_generate(TARGET encoder_io LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(encoder_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(encoder_io PRIVATE hexapod::dds hexapod::config hexapod::io)
