add_executable(hexapod_sim main.cpp hexapod_sim.cpp hexapod_sim.proto)
protobuf_generate(TARGET hexapod_sim LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(hexapod_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hexapod_sim PRIVATE hexapod::dds hexapod::config hexapod::plant)
