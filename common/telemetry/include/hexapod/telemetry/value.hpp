#pragma once
// A decoded sample as hexapod-log uses it: a flat list of named values ("pose.position_m[0]",
// "length_m[3]", "reason"), each with its unit. No DDS here: the decoder that produces these
// from a recorded payload is hexapod::telemetry_dds (type_decoder.hpp).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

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
  const std::string* unit =
      nullptr;  // points into the decoder (may be empty, never null once decoded)
  Value value;
};

// The SI unit a field's name states by its suffix, the project's naming rule (idl/*.idl):
// _ns ns, _s s, _m m, _rad rad, _n N, _mps m/s, _mps2 m/s^2, _mps3 m/s^3, _radps rad/s,
// _radps2 rad/s^2, _radps3 rad/s^3, _hz Hz. "" when the name carries none (counts, flags,
// unitless values such as a quaternion or a condition number).
std::string unitFromFieldName(std::string_view field_name);

}  // namespace hexapod::telemetry
