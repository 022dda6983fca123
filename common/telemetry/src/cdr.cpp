#include "hexapod/telemetry/cdr.hpp"

#include <charconv>
#include <cstring>

namespace hexapod::telemetry {

using idl::Prim;
using idl::Type;

double Value::asDouble() const {
  switch (kind) {
    case Kind::Int:
    case Kind::Enum: return static_cast<double>(i);
    case Kind::UInt: return static_cast<double>(u);
    case Kind::Bool: return u ? 1.0 : 0.0;
    case Kind::Float32:
    case Kind::Float64: return d;
    case Kind::String: return 0.0;
  }
  return 0.0;
}

std::string Value::text() const {
  char buf[64];
  switch (kind) {
    case Kind::Int: return std::to_string(i);
    case Kind::UInt: return std::to_string(u);
    case Kind::Bool: return u ? "true" : "false";
    case Kind::Float32: {
      auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(d));
      return std::string(buf, r.ptr);
    }
    case Kind::Float64: {
      auto r = std::to_chars(buf, buf + sizeof buf, d);
      return std::string(buf, r.ptr);
    }
    case Kind::String:
    case Kind::Enum: return s;
  }
  return {};
}

std::string jsonQuote(const std::string& s) {
  std::string o = "\"";
  for (const unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\r': o += "\\r"; break;
      case '\t': o += "\\t"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

namespace {

class Cursor {
 public:
  Cursor(const std::uint8_t* base, std::size_t size, bool little)
      : base_(base), size_(size), little_(little) {}

  void align(std::size_t n) {
    const std::size_t rem = pos_ % n;
    if (rem) need(n - rem), pos_ += n - rem;
  }
  void need(std::size_t n) const {
    if (pos_ + n > size_) {
      throw DecodeError("payload too short: need " + std::to_string(n) + " bytes at offset " +
                        std::to_string(pos_ + 4) + " of " + std::to_string(size_ + 4));
    }
  }
  std::uint64_t raw(std::size_t n) {
    align(n);
    need(n);
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint64_t b = base_[pos_ + k];
      v |= little_ ? (b << (8 * k)) : (b << (8 * (n - 1 - k)));
    }
    pos_ += n;
    return v;
  }
  std::string bytes(std::size_t n) {
    need(n);
    std::string s(reinterpret_cast<const char*>(base_ + pos_), n);
    pos_ += n;
    return s;
  }

 private:
  const std::uint8_t* base_;
  std::size_t size_;
  bool little_;
  std::size_t pos_ = 0;
};

template <class T>
T signExtend(std::uint64_t v) {
  T t;
  using U = std::make_unsigned_t<T>;
  const U u = static_cast<U>(v);
  std::memcpy(&t, &u, sizeof t);
  return t;
}

struct Walker {
  Cursor& c;
  std::vector<FieldValue>& out;

  std::string column;  // column of the value being decoded (set by value())

  void emit(const std::string& path, const std::string* unit, Value v) {
    out.push_back(FieldValue{path, column, unit, std::move(v)});
  }

  void primitive(Prim p, const std::string& path, const std::string* unit) {
    Value v;
    switch (p) {
      case Prim::Bool: v.kind = Value::Kind::Bool; v.u = c.raw(1) != 0; break;
      case Prim::Char: v.kind = Value::Kind::String; v.s = std::string(1, static_cast<char>(c.raw(1))); break;
      case Prim::Octet:
      case Prim::UInt8: v.kind = Value::Kind::UInt; v.u = c.raw(1); break;
      case Prim::Int8: v.kind = Value::Kind::Int; v.i = signExtend<std::int8_t>(c.raw(1)); break;
      case Prim::Int16: v.kind = Value::Kind::Int; v.i = signExtend<std::int16_t>(c.raw(2)); break;
      case Prim::UInt16: v.kind = Value::Kind::UInt; v.u = c.raw(2); break;
      case Prim::Int32: v.kind = Value::Kind::Int; v.i = signExtend<std::int32_t>(c.raw(4)); break;
      case Prim::UInt32: v.kind = Value::Kind::UInt; v.u = c.raw(4); break;
      case Prim::Int64: v.kind = Value::Kind::Int; v.i = signExtend<std::int64_t>(c.raw(8)); break;
      case Prim::UInt64: v.kind = Value::Kind::UInt; v.u = c.raw(8); break;
      case Prim::Float: {
        const auto bits = static_cast<std::uint32_t>(c.raw(4));
        float f;
        std::memcpy(&f, &bits, 4);
        v.kind = Value::Kind::Float32;
        v.d = f;
        break;
      }
      case Prim::Double: {
        const std::uint64_t bits = c.raw(8);
        double d;
        std::memcpy(&d, &bits, 8);
        v.kind = Value::Kind::Float64;
        v.d = d;
        break;
      }
    }
    emit(path, unit, std::move(v));
  }

  void value(const Type& t, const std::string& path, const std::string& col, const std::string* unit) {
    column = col;
    switch (t.kind) {
      case Type::Kind::Primitive: primitive(t.prim, path, unit); return;
      case Type::Kind::String: {
        const auto len = static_cast<std::uint32_t>(c.raw(4));
        Value v;
        v.kind = Value::Kind::String;
        if (len > 0) {
          v.s = c.bytes(len);
          if (!v.s.empty() && v.s.back() == '\0') v.s.pop_back();
        }
        emit(path, unit, std::move(v));
        return;
      }
      case Type::Kind::Enum: {
        const auto raw = static_cast<std::int32_t>(c.raw(4));
        Value v;
        v.kind = Value::Kind::Enum;
        v.i = raw;
        v.s = std::to_string(raw);
        for (const auto& [name, val] : t.enum_def->values) {
          if (val == raw) v.s = name;
        }
        emit(path, unit, std::move(v));
        return;
      }
      case Type::Kind::Sequence: {
        const auto n = static_cast<std::uint32_t>(c.raw(4));
        if (t.bound && n > t.bound) {
          throw DecodeError(path + ": sequence length " + std::to_string(n) + " exceeds bound " +
                            std::to_string(t.bound));
        }
        for (std::uint32_t k = 0; k < n; ++k) value(*t.element, path + "[" + std::to_string(k) + "]", col + "[]", unit);
        return;
      }
      case Type::Kind::Array: array(t, 0, path, col, unit); return;
      case Type::Kind::Struct: structure(*t.struct_def, path, col); return;
    }
  }

  void array(const Type& t, std::size_t dim, const std::string& path, const std::string& col,
             const std::string* unit) {
    for (std::uint32_t k = 0; k < t.dims[dim]; ++k) {
      const std::string idx = "[" + std::to_string(k) + "]";
      if (dim + 1 < t.dims.size()) array(t, dim + 1, path + idx, col + idx, unit);
      else value(*t.element, path + idx, col + idx, unit);
    }
  }

  void structure(const idl::StructDef& s, const std::string& prefix, const std::string& col) {
    if (s.base) structure(*s.base, prefix, col);
    for (const auto& f : s.fields) {
      value(*f.type, prefix.empty() ? f.name : prefix + "." + f.name,
            col.empty() ? f.name : col + "." + f.name, &f.unit);
    }
  }
};

}  // namespace

CdrDecoder::CdrDecoder(std::shared_ptr<const idl::StructDef> root) : root_(std::move(root)) {
  if (!root_) throw DecodeError("no type to decode");
}

void CdrDecoder::decode(const std::uint8_t* data, std::size_t size, std::vector<FieldValue>& out) const {
  out.clear();
  if (size < 4) throw DecodeError("payload shorter than its encapsulation header");
  // Encapsulation: 0x0000 CDR_BE, 0x0001 CDR_LE (plain XCDR1). Others are not plain CDR.
  if (data[0] != 0 || data[1] > 1) {
    char b[64];
    std::snprintf(b, sizeof b, "unsupported encapsulation 0x%02x%02x", data[0], data[1]);
    throw DecodeError(b);
  }
  Cursor c(data + 4, size - 4, data[1] == 1);
  Walker w{c, out, {}};
  w.structure(*root_, "", "");
}

namespace {
void columnsOf(const Type& t, const std::string& col, const std::string& unit, bool in_seq,
               std::vector<CdrDecoder::Column>& out);
void columnsOfStruct(const idl::StructDef& s, const std::string& prefix, bool in_seq,
                     std::vector<CdrDecoder::Column>& out) {
  if (s.base) columnsOfStruct(*s.base, prefix, in_seq, out);
  for (const auto& f : s.fields) columnsOf(*f.type, prefix.empty() ? f.name : prefix + "." + f.name, f.unit, in_seq, out);
}
void columnsOfArray(const Type& t, std::size_t dim, const std::string& col, const std::string& unit, bool in_seq,
                    std::vector<CdrDecoder::Column>& out) {
  for (std::uint32_t k = 0; k < t.dims[dim]; ++k) {
    const std::string c = col + "[" + std::to_string(k) + "]";
    if (dim + 1 < t.dims.size()) columnsOfArray(t, dim + 1, c, unit, in_seq, out);
    else columnsOf(*t.element, c, unit, in_seq, out);
  }
}
void columnsOf(const Type& t, const std::string& col, const std::string& unit, bool in_seq,
               std::vector<CdrDecoder::Column>& out) {
  switch (t.kind) {
    case Type::Kind::Primitive:
      out.push_back({col, unit, t.prim != Prim::Char, in_seq});
      return;
    case Type::Kind::String:
    case Type::Kind::Enum: out.push_back({col, unit, false, in_seq}); return;
    case Type::Kind::Sequence: columnsOf(*t.element, col + "[]", unit, true, out); return;
    case Type::Kind::Array: columnsOfArray(t, 0, col, unit, in_seq, out); return;
    case Type::Kind::Struct: columnsOfStruct(*t.struct_def, col, in_seq, out); return;
  }
}
}  // namespace

std::vector<CdrDecoder::Column> CdrDecoder::columns() const {
  std::vector<Column> out;
  columnsOfStruct(*root_, "", false, out);
  return out;
}

std::unique_ptr<CdrDecoder> makeDecoder(const std::string& type_name, const std::string& idl_text) {
  idl::Registry reg;
  reg.parse(idl_text, "<" + type_name + ">");
  auto def = reg.findStruct(type_name);
  if (!def) throw idl::IdlError("type " + type_name + " is not defined in its stored IDL text");
  return std::make_unique<CdrDecoder>(def);
}

}  // namespace hexapod::telemetry
