add_executable(state_estimator main.cpp state_estimator.cpp state_estimator.proto)
protobuf_generate(TARGET state_estimator LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(state_estimator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(state_estimator PRIVATE hexapod::dds hexapod::config hexapod::control)
