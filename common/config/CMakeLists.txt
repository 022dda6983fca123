# Configuration: Protobuf schemas (proto/), the generic text-format loader with
# file:line:field errors, and the geometry file -> C++ structs. See README.md.
add_library(hexapod_config
  src/text_proto.cpp
  src/geometry_config.cpp
  src/site_config.cpp
  src/site_profiles.cpp
  proto/geometry.proto
  proto/site.proto
)
add_library(hexapod::config ALIAS hexapod_config)

# Generated code goes to <build>/common/config/gen/hexapod/config/*.pb.{h,cc}, included as
# "hexapod/config/geometry.pb.h".
set(HEXAPOD_CONFIG_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${HEXAPOD_CONFIG_GEN_DIR}/hexapod/config)
protobuf_generate(TARGET hexapod_config LANGUAGE cpp APPEND_PATH
  PROTOC_OUT_DIR ${HEXAPOD_CONFIG_GEN_DIR}/hexapod/config)

target_include_directories(hexapod_config PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${HEXAPOD_CONFIG_GEN_DIR})
target_link_libraries(hexapod_config PUBLIC protobuf::libprotobuf hexapod::kinematics)
target_link_libraries(hexapod_config PRIVATE fmt::fmt)
