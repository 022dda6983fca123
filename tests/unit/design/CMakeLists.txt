hexapod_add_test(NAME test_design
  SOURCES test_statics.cpp test_resolution.cpp test_joint_angles.cpp test_workspace.cpp
  LIBS hexapod::design)

# The hexapod-design command line on the bundled geometries (starts the real executable).
if(TARGET hexapod-design)
  set(_geo ${PROJECT_SOURCE_DIR}/deploy/geometry)
  set(_fix ${PROJECT_SOURCE_DIR}/tests/unit/config/fixtures)
  add_test(NAME design_cli_all_json
    COMMAND hexapod-design all ${_geo}/example.pbtxt --json --out-dir ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  set_tests_properties(design_cli_all_json PROPERTIES LABELS integration TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\"analysis\": ?\"workspace\"")
  add_test(NAME design_cli_similar_is_singular
    COMMAND hexapod-design conditioning ${_geo}/paper_similar.pbtxt)
  set_tests_properties(design_cli_similar_is_singular PROPERTIES LABELS integration TIMEOUT 60
    PASS_REGULAR_EXPRESSION "home +inf +inf +inf .*SINGULAR")
  add_test(NAME design_cli_bad_config
    COMMAND hexapod-design legs ${_fix}/bad_mass.pbtxt)
  set_tests_properties(design_cli_bad_config PROPERTIES LABELS integration TIMEOUT 60
    PASS_REGULAR_EXPRESSION "bad_mass\\.pbtxt:[0-9]+:[0-9]+: payload\\.mass_kg: must be > 0")
  add_test(NAME design_cli_bad_usage
    COMMAND hexapod-design resolutoin ${_geo}/example.pbtxt)
  set_tests_properties(design_cli_bad_usage PROPERTIES LABELS integration TIMEOUT 60
    PASS_REGULAR_EXPRESSION "did you mean 'resolution'")
  # The executable itself: a subcommand's --help exits 0 (no regex: ctest checks the status).
  add_test(NAME design_cli_help COMMAND hexapod-design loads --help)
  set_tests_properties(design_cli_help PROPERTIES LABELS integration TIMEOUT 60)
endif()

# hexapod-design's plot styles, legends and captions, and its command line parsed in-process
# (the tool's library, no executable).
if(TARGET hexapod_design_tool)
  hexapod_add_test(NAME test_design_tool SOURCES test_plot_style.cpp test_command_line.cpp
    LIBS hexapod_design_tool)
  target_include_directories(test_design_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# The docs' design examples and figures against what the tools print now: regenerated into the
# build tree (tests/unit/design/gen-design-docs/) and diffed (tools/gen-design-docs --check).
# The examples show the files gnuplot wrote, so the check needs it as the docs were made with it.
find_program(HEXAPOD_GNUPLOT gnuplot)
if(TARGET hexapod-design AND HEXAPOD_GNUPLOT)
  add_test(NAME design_docs_drift
    COMMAND ${PROJECT_SOURCE_DIR}/tools/gen-design-docs --build ${PROJECT_BINARY_DIR} --check
            --out ${CMAKE_CURRENT_BINARY_DIR}/gen-design-docs)
  set_tests_properties(design_docs_drift PROPERTIES LABELS integration TIMEOUT 300)
elseif(TARGET hexapod-design)
  message(STATUS "gnuplot not found: design_docs_drift (docs/design-tools.md) not checked")
endif()
