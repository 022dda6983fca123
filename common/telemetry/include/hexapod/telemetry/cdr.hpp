#pragma once
// Table-driven decoder of plain CDR (XCDR1, as Fast DDS 2.9 / Fast CDR 1.0 write it) driven by a
// parsed IDL struct: turns a recorded payload (with its 4-byte encapsulation header) into a flat
// list of named values ("pose.position[0]", "lengths[3]", "label").
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hexapod/telemetry/idl.hpp"

namespace hexapod::telemetry {

class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Value {
  enum class Kind { Int, UInt, Float32, Float64, Bool, String, Enum };
  Kind kind = Kind::Int;
  std::int64_t i = 0;
  std::uint64_t u = 0;
  double d = 0.0;
  std::string s;  // String, Enum (enumerator name)

  bool isNumeric() const { return kind != Kind::String; }
  double asDouble() const;
  // Exact text: shortest form that reads back to the same float/double.
  std::string text() const;
};

struct FieldValue {
  std::string path;    // "extra[2]", "pose.position_m[0]"
  std::string column;  // path with sequence indices as "[]": "extra[]" (fixed arrays keep theirs)
  const std::string* unit = nullptr;  // points into the decoder's IDL (may be empty)
  Value value;
};

class CdrDecoder {
 public:
  explicit CdrDecoder(std::shared_ptr<const idl::StructDef> root);
  // Decodes `size` bytes (encapsulation header included) into `out` (cleared first).
  void decode(const std::uint8_t* data, std::size_t size, std::vector<FieldValue>& out) const;
  const idl::StructDef& root() const { return *root_; }

  // The columns of the type, from its IDL (not from data): one per primitive of fixed layout,
  // one per primitive inside a sequence ("extra[]", "points[].x"), with units.
  struct Column {
    std::string name;
    std::string unit;
    bool numeric = true;
    bool sequence = false;
  };
  std::vector<Column> columns() const;

 private:
  std::shared_ptr<const idl::StructDef> root_;
};

// Loads the type of a TypeDefinition (its IDL text) and builds its decoder; throws idl::IdlError.
std::unique_ptr<CdrDecoder> makeDecoder(const std::string& type_name, const std::string& idl_text);

// JSON string literal (quotes included).
std::string jsonQuote(const std::string& s);

}  // namespace hexapod::telemetry
