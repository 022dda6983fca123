# hexapod-kin: batch kinematics over JSON lines (nlohmann-json parses and prints them). The
# handlers are a small library so the unit tests can call them without a process.
add_library(hexapod_kin_tool STATIC commands.cpp)
target_include_directories(hexapod_kin_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_kin_tool PUBLIC hexapod::kinematics nlohmann_json::nlohmann_json)

add_executable(hexapod-kin main.cpp)
target_link_libraries(hexapod-kin PRIVATE hexapod_kin_tool)
target_link_libraries(hexapod-kin PRIVATE hexapod::cli)
hexapod_cli_docs(hexapod-kin)
