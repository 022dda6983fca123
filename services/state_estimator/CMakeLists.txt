# The per-sample logic, without DDS: unit-tested (allocation-free) in tests/unit/services.
add_library(hexapod_state_estimator_cycle STATIC estimator_cycle.cpp)
add_library(hexapod::state_estimator_cycle ALIAS hexapod_state_estimator_cycle)
target_include_directories(hexapod_state_estimator_cycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/common/dds/include)
target_link_libraries(hexapod_state_estimator_cycle PUBLIC hexapod::control hexapod::idl PRIVATE fmt::fmt)

add_executable(state_estimator main.cpp state_estimator.cpp state_estimator.proto)
protobuf_generate(TARGET state_estimator LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(state_estimator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(state_estimator PRIVATE hexapod_state_estimator_cycle hexapod::dds hexapod::config hexapod::control)
hexapod_cli_docs(state_estimator)
