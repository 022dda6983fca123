# The per-step logic, without DDS: unit-tested (allocation-free) in tests/unit/services.
add_library(hexapod_sim_cycle STATIC sim_cycle.cpp)
add_library(hexapod::sim_cycle ALIAS hexapod_sim_cycle)
target_include_directories(hexapod_sim_cycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_sim_cycle PUBLIC hexapod::plant hexapod::control hexapod::idl)

# The config file -> the plant it simulates (also read by hexapod-bench faults).
add_library(hexapod_sim_config STATIC sim_config.cpp hexapod_sim.proto)
add_library(hexapod::sim_config ALIAS hexapod_sim_config)
protobuf_generate(TARGET hexapod_sim_config LANGUAGE cpp APPEND_PATH
  IMPORT_DIRS ${HEXAPOD_DDS_PROTO_DIR})
target_include_directories(hexapod_sim_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hexapod_sim_config PUBLIC hexapod_sim_cycle hexapod::dds hexapod::config hexapod::plant)

add_executable(hexapod_sim main.cpp hexapod_sim.cpp)
target_include_directories(hexapod_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_sim PRIVATE hexapod_sim_cycle hexapod_sim_config hexapod::dds
  hexapod::config hexapod::plant)
hexapod_cli_docs(hexapod_sim)
