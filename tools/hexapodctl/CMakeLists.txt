# hexapodctl: the command-line client of the TCS interface. Argument, unit and track-file
# parsing are a library without DDS so tests/unit/hexapodctl tests them directly.
add_library(hexapodctl_cli STATIC args.cpp units.cpp track_csv.cpp)
target_include_directories(hexapodctl_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(hexapodctl_cli PUBLIC cxx_std_20)

add_executable(hexapodctl main.cpp client.cpp print.cpp)
target_link_libraries(hexapodctl PRIVATE hexapodctl_cli hexapod::dds nlohmann_json::nlohmann_json)
