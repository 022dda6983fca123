add_executable(trajectory_planner main.cpp trajectory_planner.cpp messages.cpp config.cpp trajectory_planner.proto)
protobuf_generate(TARGET trajectory_planner LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(trajectory_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(trajectory_planner PRIVATE hexapod::dds hexapod::config hexapod::tcs fmt::fmt)
