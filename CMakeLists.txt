cmake_minimum_required(VERSION 3.25)
project(hexapod VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
# The install rules are the Debian package's (cmake/HexapodPackage.cmake): prefix /usr, configs
# in /etc/hexapod, units in /lib/systemd/system. To stage elsewhere: DESTDIR=... cmake --install.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix (the package's)" FORCE)
endif()
# Warnings, -Werror, sanitizers, debug info, linker, precompiled headers (HEXAPOD_* options).
include(HexapodBuildOptions)

include(CTest)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
include(Catch)

include(HexapodHelpers)
include(HexapodCli)

# Dependencies point one way: math libraries (Eigen only) -> config (Protobuf) ->
# dds (Fast DDS + generated types) -> services and tools (checked below, after every target
# exists). Every folder listed must exist (hexapod_add_subdirectory stops the configure otherwise).
foreach(dir
    common/kinematics common/design common/control common/trajectory common/tcs common/plant common/io
    common/cli common/config common/telemetry common/security idl common/dds
    services/encoder_io services/state_estimator services/controller services/actuator_io
    services/trajectory_planner services/hexapod_sim services/recorder services/console
    deploy/systemd tools tests)
  hexapod_add_subdirectory(${dir})
endforeach()

include(HexapodLayering)
hexapod_check_layering(
  TARGETS hexapod::kinematics hexapod::design hexapod::control hexapod::trajectory hexapod::tcs
          hexapod::plant hexapod::io hexapod::security
  FORBIDDEN hexapod::config hexapod::dds hexapod::idl hexapod::telemetry protobuf::libprotobuf
            protobuf::libprotobuf-lite fastrtps fastcdr
  FORBIDDEN_REGEX "protobuf|fastrtps|fastcdr")

hexapod_finish_build_options()
include(HexapodPackage)
