#pragma once
// A parser for the IDL subset this project uses, enough to decode recorded CDR payloads:
// modules, structs (with inheritance), enums, typedefs, integer constants, primitives
// (boolean, char, octet, [unsigned] short/long/long long, int8..uint64, float, double),
// string / string<N>, fixed arrays (any dimensions), sequence<T> / sequence<T, N>, nested and
// scoped type names. Annotations are skipped except @key and @unit("..."). Units of a member
// come from @unit("m") or from its trailing comment: "// [m] ..." or "// ... unit: m" /
// "units: m". Unsupported constructs (union, bitset, wstring, ...) are an error naming file:line.
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hexapod::telemetry::idl {

class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Prim { Bool, Char, Octet, Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float, Double };

struct StructDef;
struct EnumDef;

struct Type {
  enum class Kind { Primitive, String, Sequence, Array, Struct, Enum };
  Kind kind = Kind::Primitive;
  Prim prim = Prim::Int32;
  std::uint32_t bound = 0;               // string<N> / sequence<T, N>; 0 = unbounded
  std::vector<std::uint32_t> dims;       // Array
  std::shared_ptr<const Type> element;   // Sequence, Array
  std::shared_ptr<const StructDef> struct_def;
  std::shared_ptr<const EnumDef> enum_def;
};
using TypePtr = std::shared_ptr<const Type>;

struct Field {
  std::string name;
  TypePtr type;
  std::string unit;     // "" if none given
  std::string comment;  // trailing comment text
  bool key = false;
};

struct StructDef {
  std::string name;  // fully scoped, e.g. "hexapod::msg::SensorLengths"
  std::shared_ptr<const StructDef> base;
  std::vector<Field> fields;
  std::string file;
};

struct EnumDef {
  std::string name;
  std::vector<std::pair<std::string, std::int64_t>> values;
};

class Registry {
 public:
  // Parses one IDL source. Names it defines become visible to later parse() calls.
  void parse(std::string_view text, const std::string& file_name);
  // Reads a file, or every *.idl file of a directory (in name order, includes first).
  void parseFile(const std::string& path);

  std::shared_ptr<const StructDef> findStruct(const std::string& scoped_name) const;
  std::vector<std::string> structNames() const;
  // Source text of the file that defines `struct_name` with the files it includes (for storing
  // in a recording). Empty if unknown.
  std::string sourceFor(const std::string& struct_name) const;

 private:
  friend class Parser;
  std::map<std::string, TypePtr> types_;                 // scoped name -> type
  std::map<std::string, std::int64_t> constants_;
  std::map<std::string, std::string> sources_;           // file name -> text
  std::map<std::string, std::vector<std::string>> includes_;  // file -> included file names
  std::map<std::string, std::string> defined_in_;        // struct name -> file
};

}  // namespace hexapod::telemetry::idl
