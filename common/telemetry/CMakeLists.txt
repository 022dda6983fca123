# hexapod::telemetry: the recording file format (Protobuf records framed with a CRC-32), segment
# writer with rotation and index, reader with resynchronisation, decoded values and units.
# Protobuf only: no DDS here (the DDS side, with the TypeObject decoder, is hexapod::telemetry_dds).
add_library(hexapod_telemetry
  proto/recording.proto
  src/framing.cpp
  src/reader.cpp
  src/writer.cpp
  src/gaps.cpp
  src/value.cpp)
add_library(hexapod::telemetry ALIAS hexapod_telemetry)
protobuf_generate(TARGET hexapod_telemetry LANGUAGE cpp APPEND_PATH
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(hexapod_telemetry PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR}/proto
  ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hexapod_telemetry PUBLIC protobuf::libprotobuf PRIVATE ZLIB::ZLIB)
set_target_properties(hexapod_telemetry PROPERTIES POSITION_INDEPENDENT_CODE ON)

# hexapod::telemetry_dds: the DDS side: the opaque DDS type used by the recorder and hexapod-log
# replay, and types in recordings as Fast DDS TypeObjects decoded through DynamicData.
add_library(hexapod_telemetry_dds dds/src/raw_type.cpp dds/src/type_objects.cpp dds/src/type_decoder.cpp
  dds/src/decode_walk.cpp dds/src/type_idl.cpp)
add_library(hexapod::telemetry_dds ALIAS hexapod_telemetry_dds)
target_include_directories(hexapod_telemetry_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dds/include)
target_link_libraries(hexapod_telemetry_dds PUBLIC hexapod::telemetry fastrtps fastcdr PRIVATE fmt::fmt)
