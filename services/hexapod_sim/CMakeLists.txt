# The per-step logic, without DDS: unit-tested (allocation-free) in tests/unit/services.
add_library(hexapod_sim_cycle STATIC sim_cycle.cpp)
add_library(hexapod::sim_cycle ALIAS hexapod_sim_cycle)
target_include_directories(hexapod_sim_cycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_sim_cycle PUBLIC hexapod::plant hexapod::idl)

add_executable(hexapod_sim main.cpp hexapod_sim.cpp hexapod_sim.proto)
protobuf_generate(TARGET hexapod_sim LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(hexapod_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hexapod_sim PRIVATE hexapod_sim_cycle hexapod::dds hexapod::config hexapod::plant)
hexapod_cli_docs(hexapod_sim)
