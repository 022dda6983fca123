# hexapod-design: the design paper's analyses from a geometry file (docs/design-tools.md).
# Everything but main() is a library so that the tests reach the plot styles and captions.
add_library(hexapod_design_tool STATIC
  report.cpp analysis_support.cpp analyses_legs.cpp analyses_statics.cpp analysis_workspace.cpp
  analysis_conditioning.cpp analysis_crb.cpp workspace_output.cpp plot_style.cpp command_line.cpp)
target_include_directories(hexapod_design_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexapod_design_tool PUBLIC hexapod::design hexapod::config
  hexapod::trajectory hexapod::cli PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
# GCC 12 reports a false -Wmaybe-uninitialized inside std::variant<double, std::string> when
# table rows are built from initializer lists (GCC bug 105562 family); the code is fine.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(analyses_legs.cpp analyses_statics.cpp analysis_workspace.cpp
    analysis_conditioning.cpp analysis_crb.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

add_executable(hexapod-design main.cpp)
target_link_libraries(hexapod-design PRIVATE hexapod_design_tool)
# Its man page and bash completion, from the same definitions.
hexapod_cli_docs(hexapod-design)
