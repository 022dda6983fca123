#pragma once
// Types in recordings, from Fast DDS itself (target hexapod::telemetry_dds).
//
// Writing: describeType() turns a type registered in Fast DDS's TypeObjectFactory (the
// generated registerXTypes(), hexapod::idl::registerAllTypes()) into a TypeDefinition that
// carries the complete TypeObject of the type and of every type it refers to, CDR-serialized.
//
// Reading: TypeDecoder::load() checks such a definition without trusting it (sizes bounded,
// every reference resolved inside the definition, no cycles, only the kinds listed below),
// registers it and builds a DynamicType; decode() reads a recorded CDR payload through
// DynamicPubSubType into DynamicData and flattens it to named values. Supported kinds: the
// primitives, string<N> / string, enum, struct (with base), alias, array (any dimensions),
// sequence<T[, N]>. Anything else is a DecodeError naming what is wrong; no input hangs or
// crashes.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hexapod/telemetry/value.hpp"
#include "recording.pb.h"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace hexapod::telemetry {

// Bounds on what a recording may claim (larger is corruption, not data).
inline constexpr std::size_t kMaxTypeObjectBytes = 64u << 10;  // one serialized TypeObject
inline constexpr std::size_t kMaxTypeEntries = 256;            // entries of one definition
inline constexpr std::size_t kMaxTypeDepth = 32;               // nesting of structs / collections
inline constexpr std::size_t kMaxDecodedValues = 1u << 20;     // leaf values of one sample

// False (and *why set) if the factory does not know `type_name` or it uses kinds not listed above.
bool describeType(const std::string& type_name, pb::TypeDefinition& out,
                  std::string* why = nullptr);

class TypeDecoder {
 public:
  // Throws DecodeError: "<type>: type object <k> (<name>): <what>" with the byte offset inside
  // the entry where that is known.
  static std::unique_ptr<TypeDecoder> load(const pb::TypeDefinition& definition);
  ~TypeDecoder();
  TypeDecoder(const TypeDecoder&) = delete;
  TypeDecoder& operator=(const TypeDecoder&) = delete;

  // Decodes `size` bytes (encapsulation header included) into `out` (cleared first). Throws
  // DecodeError naming the first byte offset that does not fit the type.
  void decode(const std::uint8_t* data, std::size_t size, std::vector<FieldValue>& out) const;
  const std::string& typeName() const;

  // The columns of the type (from the type, not from data): one per primitive of fixed
  // layout, one per primitive inside a sequence ("extra[]", "points[].x"), with units.
  struct Column {
    std::string name;
    std::string unit;
    bool numeric = true;
    bool sequence = false;
    std::string type;  // IDL spelling of the leaf: "double", "string<120>", "hexapod::msg::X"
  };
  const std::vector<Column>& columns() const;

  // The type as OMG IDL text: every type it refers to first, each inside its modules, then the
  // type itself (typeName() names it). For MCAP `omgidl` schemas. Throws DecodeError for a kind
  // IDL cannot spell inline (a sequence of arrays).
  std::string idl() const;

  // Puts the type's complete TypeIdentifier and TypeObject into `type` (with auto-fill off), so
  // a writer of it announces the type in its discovery data (hexapod-log replay).
  void announceIn(eprosima::fastdds::dds::TopicDataType& type) const;

  struct Impl;

 private:
  explicit TypeDecoder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexapod::telemetry
