# hexapodctl: the command-line client of the TCS interface. Argument and track-file parsing
# and the output formatting are a library without DDS participants so tests/unit/hexapodctl
# tests them directly (the formatting reads the IDL types only).
add_library(hexapodctl_cli STATIC args.cpp fault_args.cpp csv_lines.cpp track_csv.cpp telescope_file.cpp
  print.cpp)
target_include_directories(hexapodctl_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(hexapodctl_cli PUBLIC cxx_std_20)
target_link_libraries(hexapodctl_cli PUBLIC hexapod::cli hexapod::idl
                                     PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

# The TCS interface's client side (client.hpp): hexapodctl's and hexapod-console's, so that the
# console commands through exactly the same code (ids, sender, acks).
add_library(hexapod_tcs_client STATIC client.cpp)
add_library(hexapod::tcs_client ALIAS hexapod_tcs_client)
target_include_directories(hexapod_tcs_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_tcs_client PUBLIC hexapod::dds)

add_executable(hexapodctl main.cpp)
target_link_libraries(hexapodctl PRIVATE hexapodctl_cli hexapod_tcs_client hexapod::dds)
hexapod_cli_docs(hexapodctl)
