# The command-line convention of every tool and service (CLI11) and the unit grammar of every
# quantity a person types. No DDS, no Eigen: plain C++.
find_package(CLI11 REQUIRED)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/hexapod/cli/version.hpp @ONLY)
add_library(hexapod_cli
  src/quantity.cpp
  src/app.cpp
  src/docs.cpp
)
add_library(hexapod::cli ALIAS hexapod_cli)
target_include_directories(hexapod_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(hexapod_cli PUBLIC CLI11::CLI11)
