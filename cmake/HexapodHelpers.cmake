# Adds a subdirectory of the project; a folder that is listed but missing (or has no
# CMakeLists.txt) stops the configure: a typo or a half-landed move must not drop a library or
# its tests silently.
function(hexapod_add_subdirectory dir)
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    message(FATAL_ERROR "hexapod_add_subdirectory: ${dir}/CMakeLists.txt does not exist")
  endif()
  add_subdirectory(${PROJECT_SOURCE_DIR}/${dir})
endfunction()

# hexapod_add_test(NAME name SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s])
# A Catch2 test executable whose cases are discovered into ctest. One naming scheme, checked
# here: the target is test_<lib> (test_<lib>_<part> when a library has several, test_integration_
# <part> for tests that start processes), each source is test_<what>.cpp, the first Catch2 tag
# of a case is its library ([kinematics][fk]; fault paths add [fault]), the ctest label is unit
# (default) or integration (starts processes).
function(hexapod_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_NAME MATCHES "^test_[a-z0-9_]+$")
    message(FATAL_ERROR "hexapod_add_test: target '${T_NAME}' is not named test_<lib>[_<part>]")
  endif()
  # The test's own sources (plain names in its folder) follow the scheme; generated sources and
  # code compiled in from elsewhere (given by path) are not test files.
  foreach(src IN LISTS T_SOURCES)
    if(src MATCHES "/")
      continue()
    endif()
    get_filename_component(src_name ${src} NAME)
    if(NOT src_name MATCHES "^test_[a-z0-9_]+\\.cpp$")
      message(FATAL_ERROR "hexapod_add_test(${T_NAME}): source '${src}' is not named test_<what>.cpp")
    endif()
  endforeach()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE Catch2::Catch2WithMain ${T_LIBS})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  catch_discover_tests(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
  if("unit" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY HEXAPOD_UNIT_TEST_TARGETS ${T_NAME})
  endif()
endfunction()
