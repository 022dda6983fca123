# Build mechanics shared by every target: warnings (and -Werror for CI), sanitizers, debug
# info level, linker, precompiled headers. Included once from the top CMakeLists.txt before
# any target; hexapod_finish_build_options() runs after the last add_subdirectory.
# Measured figures behind the defaults are in docs/building.md.

option(HEXAPOD_WERROR "Treat compiler warnings as errors (tools/test turns it on)" OFF)
set(HEXAPOD_SANITIZE "" CACHE STRING
  "Comma-separated list of sanitizers for every target, e.g. address,undefined (empty: none)")
set(HEXAPOD_DEBUG_INFO "line" CACHE STRING
  "Debug info of the RelWithDebInfo/Debug builds: full (-g), line (-g1: backtraces and line \
numbers, no local variables) or none")
set_property(CACHE HEXAPOD_DEBUG_INFO PROPERTY STRINGS full line none)
set(HEXAPOD_LINKER "auto" CACHE STRING "Linker: auto (lld when installed, else the default), lld, gold or default")
set_property(CACHE HEXAPOD_LINKER PROPERTY STRINGS auto lld gold default)
# compile_commands.json, for clang-tidy (tools/lint).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
option(HEXAPOD_PCH "Precompiled headers for the Fast DDS, Protobuf, Eigen and Catch2 headers" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(HEXAPOD_WERROR)
  add_compile_options(-Werror)
endif()

# -g costs ~20 % of the compile time of the Eigen-heavy TUs (solver_detail.cpp: 18.0 s user with
# -g, 15.1 s with -g1, 14.8 s without) and most of the link time; -g1 keeps what a crash report
# and the sanitizers need.
if(NOT HEXAPOD_DEBUG_INFO MATCHES "^(full|line|none)$")
  message(FATAL_ERROR "HEXAPOD_DEBUG_INFO='${HEXAPOD_DEBUG_INFO}': expected full, line or none")
endif()
if(NOT HEXAPOD_DEBUG_INFO STREQUAL "full")
  foreach(config RELWITHDEBINFO DEBUG)
    string(REGEX REPLACE "(^| )-g( |$)" " " flags "${CMAKE_CXX_FLAGS_${config}}")
    if(HEXAPOD_DEBUG_INFO STREQUAL "line")
      string(APPEND flags " -g1")
    endif()
    string(STRIP "${flags}" flags)
    set(CMAKE_CXX_FLAGS_${config} "${flags}")
  endforeach()
endif()

if(HEXAPOD_SANITIZE)
  string(REPLACE "," ";" sanitizers "${HEXAPOD_SANITIZE}")
  foreach(s IN LISTS sanitizers)
    if(NOT s MATCHES "^(address|undefined|leak|thread)$")
      message(FATAL_ERROR "HEXAPOD_SANITIZE: unknown sanitizer '${s}' (address, undefined, leak, thread)")
    endif()
  endforeach()
  if("thread" IN_LIST sanitizers AND ("address" IN_LIST sanitizers OR "leak" IN_LIST sanitizers))
    message(FATAL_ERROR "HEXAPOD_SANITIZE: thread cannot be combined with address or leak")
  endif()
  string(REPLACE ";" "," sanitizers "${sanitizers}")
  # No recovery: a UBSan finding fails the test instead of scrolling past in its output.
  add_compile_options(-fsanitize=${sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${sanitizers})
endif()

if(HEXAPOD_LINKER STREQUAL "auto")
  find_program(HEXAPOD_LLD ld.lld)
  set(linker_flag "")
  if(HEXAPOD_LLD)
    set(linker_flag -fuse-ld=lld)
  endif()
elseif(HEXAPOD_LINKER MATCHES "^(lld|gold)$")
  set(linker_flag -fuse-ld=${HEXAPOD_LINKER})
elseif(HEXAPOD_LINKER STREQUAL "default")
  set(linker_flag "")
else()
  message(FATAL_ERROR "HEXAPOD_LINKER='${HEXAPOD_LINKER}': expected auto, lld, gold or default")
endif()
if(linker_flag)
  add_link_options(${linker_flag})
endif()

# Precompiled headers. A PCH is reused across targets only when the compile flags match, so
# there is one host target per family, each compiled once, and every other target of the
# family reuses it (REUSE_FROM); hexapod_finish_build_options() picks the family from what a
# target links, so no CMakeLists.txt below has to know about PCHs:
#   tests  - Catch2 + Eigen: every target linking Catch2 (the hexapod_add_test targets)
#   dds    - Fast DDS, fastcdr, Protobuf, spdlog, Eigen: hexapod_dds and what links it
#   eigen  - Eigen: the math libraries and the tools on them
# CMake adds -Winvalid-pch, so with HEXAPOD_WERROR a PCH that does not fit fails the build
# instead of silently compiling without it.
set(HEXAPOD_PCH_DIR ${CMAKE_CURRENT_LIST_DIR}/pch)

function(hexapod_pch_host family)
  add_library(hexapod_pch_${family} OBJECT ${HEXAPOD_PCH_DIR}/pch_host.cpp)
  target_link_libraries(hexapod_pch_${family} PRIVATE ${ARGN})
  target_precompile_headers(hexapod_pch_${family} PRIVATE ${HEXAPOD_PCH_DIR}/${family}.hpp)
endfunction()

# The family of a target from its direct link libraries; empty: no PCH.
function(hexapod_pch_family target out)
  get_target_property(libs ${target} LINK_LIBRARIES)
  set(family "")
  if(target STREQUAL "hexapod_dds")
    set(family dds)
  elseif(libs)
    foreach(lib IN LISTS libs)
      if(lib MATCHES "^Catch2::")
        set(family tests)
        break()
      elseif(lib MATCHES "^hexapod(::|_)dds$")
        set(family dds)
      elseif(family STREQUAL "" AND lib MATCHES
             "^(Eigen3::Eigen|hexapod::(kinematics|control|design|plant|trajectory))$")
        set(family eigen)
      endif()
    endforeach()
  endif()
  set(${out} ${family} PARENT_SCOPE)
endfunction()

function(hexapod_apply_pch dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(NOT type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|OBJECT_LIBRARY)$"
       OR t MATCHES "^hexapod_pch_")
      continue()
    endif()
    hexapod_pch_family(${t} family)
    if(family)
      target_precompile_headers(${t} REUSE_FROM hexapod_pch_${family})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    hexapod_apply_pch(${sub})
  endforeach()
endfunction()

# Generated code (protoc, fastddsgen) is exempt from -Werror: it is not ours to fix.
function(hexapod_exempt_generated dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY" OR type STREQUAL "UTILITY")
      continue()
    endif()
    get_target_property(sources ${t} SOURCES)
    set(generated "")
    set(own "")
    foreach(src IN LISTS sources)
      if(src MATCHES "\\.(pb\\.cc|cxx)$")
        list(APPEND generated ${src})
      elseif(src MATCHES "\\.(cpp|cc)$")
        list(APPEND own ${src})
      endif()
    endforeach()
    if(generated AND NOT own)
      # All generated (hexapod_idl): a target option, because a source with COMPILE_OPTIONS of
      # its own is left out of the unity build.
      target_compile_options(${t} PRIVATE -Wno-error)
    else()
      foreach(src IN LISTS generated)
        set_property(SOURCE ${src} TARGET_DIRECTORY ${t} APPEND PROPERTY COMPILE_OPTIONS -Wno-error)
      endforeach()
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    hexapod_exempt_generated(${sub})
  endforeach()
endfunction()

function(hexapod_finish_build_options)
  if(HEXAPOD_PCH)
    hexapod_pch_host(tests Catch2::Catch2 Eigen3::Eigen)
    hexapod_pch_host(dds fastrtps fastcdr protobuf::libprotobuf spdlog::spdlog Eigen3::Eigen)
    hexapod_pch_host(eigen Eigen3::Eigen)
    hexapod_apply_pch(${PROJECT_SOURCE_DIR})
  endif()
  if(HEXAPOD_WERROR)
    hexapod_exempt_generated(${PROJECT_SOURCE_DIR})
  endif()
  # `cmake --build B --target unit_tests` builds exactly what `ctest -L unit` runs (the
  # sanitizer pass of tools/test builds only this).
  get_property(unit_targets GLOBAL PROPERTY HEXAPOD_UNIT_TEST_TARGETS)
  add_custom_target(unit_tests DEPENDS ${unit_targets})
endfunction()
