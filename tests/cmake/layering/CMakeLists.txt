# A configure-only project for the layering check's own test (tests/CMakeLists.txt): a
# "math" library that reaches a forbidden one through a middle library, or through a plain
# library path, must stop the configure; a clean one must not. -DCASE=bad|bad_path|clean.
cmake_minimum_required(VERSION 3.25)
project(layering_check NONE)
include(${HEXAPOD_CMAKE_DIR}/HexapodLayering.cmake)

add_library(eigen INTERFACE)
add_library(proto INTERFACE)
add_library(ns::proto ALIAS proto)
add_library(middle INTERFACE)
add_library(math INTERFACE)
target_link_libraries(math INTERFACE eigen middle)
if(CASE STREQUAL "bad")
  target_link_libraries(middle INTERFACE $<LINK_ONLY:ns::proto>)
elseif(CASE STREQUAL "bad_path")
  target_link_libraries(middle INTERFACE /usr/lib/libprotobuf.so)
elseif(NOT CASE STREQUAL "clean")
  message(FATAL_ERROR "CASE must be bad, bad_path or clean")
endif()
hexapod_check_layering(TARGETS math FORBIDDEN ns::proto FORBIDDEN_REGEX "protobuf")
message(STATUS "layering check passed")
