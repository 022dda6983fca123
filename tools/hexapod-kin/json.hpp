#pragma once
// A small strict JSON reader (RFC 8259 values; depth-limited, never throws past parse()) and
// writers that print doubles with %.17g. Enough for one request per line.
#include <string>
#include <utility>
#include <vector>

namespace hexapod::kin {

struct JsonValue {
  enum class Type { Null, Bool, Number, String, Array, Object };
  Type type = Type::Null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<JsonValue> array;
  std::vector<std::pair<std::string, JsonValue>> object;

  /// Member of an object, nullptr if absent (or not an object).
  const JsonValue* find(const std::string& key) const;
};

/// Parses one JSON text; throws std::runtime_error("... at column N") on malformed input.
JsonValue parseJson(const std::string& text);

/// Appends a JSON number (%.17g; non-finite values are written as null).
void appendNumber(std::string& out, double v);
/// Appends a JSON string literal with escapes.
void appendString(std::string& out, const std::string& s);

}  // namespace hexapod::kin
