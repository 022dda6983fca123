# hexapod-design: the design paper's analyses from a geometry file (docs/design-tools.md).
add_executable(hexapod-design main.cpp report.cpp analyses.cpp workspace_output.cpp)
target_include_directories(hexapod-design PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod-design PRIVATE hexapod::design hexapod::config hexapod::trajectory
  fmt::fmt nlohmann_json::nlohmann_json)
# GCC 12 reports a false -Wmaybe-uninitialized inside std::variant<double, std::string> when
# table rows are built from initializer lists (GCC bug 105562 family); the code is fine.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(analyses.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
