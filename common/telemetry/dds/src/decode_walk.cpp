// Reading one decoded sample along the decoder's plan (decoder_plan.hpp): every leaf through
// the DynamicData getter of its kind, nested values through loaned sub-data.
#include <fastrtps/types/DynamicData.h>

#include "decoder_plan.hpp"

namespace hexapod::telemetry::detail {

namespace {

struct Walker {
  const TypeDecoder::Impl& impl;
  std::vector<FieldValue>& out;

  static void check(ft::ReturnCode_t rc, const std::string& path) {
    if (rc != ft::ReturnCode_t::RETCODE_OK)
      throw DecodeError(path + ": value not readable from the decoded data");
  }

  void leaf(const Node& n, ft::DynamicData* c, ft::MemberId id, const std::string& path,
            const std::string& col) {
    if (out.size() >= kMaxDecodedValues)
      throw DecodeError("more than " + std::to_string(kMaxDecodedValues) + " values");
    Value v;
    switch (n.leaf) {
      case ft::TK_BOOLEAN: {
        bool b = false;
        check(c->get_bool_value(b, id), path);
        v.kind = Value::Kind::Bool;
        v.u = b;
        break;
      }
      case ft::TK_BYTE: {
        ft::octet b = 0;
        check(c->get_byte_value(b, id), path);
        v.kind = Value::Kind::UInt;
        v.u = b;
        break;
      }
      case ft::TK_INT16: {
        std::int16_t x = 0;
        check(c->get_int16_value(x, id), path);
        v.kind = Value::Kind::Int;
        v.i = x;
        break;
      }
      case ft::TK_INT32: {
        std::int32_t x = 0;
        check(c->get_int32_value(x, id), path);
        v.kind = Value::Kind::Int;
        v.i = x;
        break;
      }
      case ft::TK_INT64: {
        std::int64_t x = 0;
        check(c->get_int64_value(x, id), path);
        v.kind = Value::Kind::Int;
        v.i = x;
        break;
      }
      case ft::TK_UINT16: {
        std::uint16_t x = 0;
        check(c->get_uint16_value(x, id), path);
        v.kind = Value::Kind::UInt;
        v.u = x;
        break;
      }
      case ft::TK_UINT32: {
        std::uint32_t x = 0;
        check(c->get_uint32_value(x, id), path);
        v.kind = Value::Kind::UInt;
        v.u = x;
        break;
      }
      case ft::TK_UINT64: {
        std::uint64_t x = 0;
        check(c->get_uint64_value(x, id), path);
        v.kind = Value::Kind::UInt;
        v.u = x;
        break;
      }
      case ft::TK_FLOAT32: {
        float x = 0;
        check(c->get_float32_value(x, id), path);
        v.kind = Value::Kind::Float32;
        v.d = x;
        break;
      }
      case ft::TK_FLOAT64: {
        double x = 0;
        check(c->get_float64_value(x, id), path);
        v.kind = Value::Kind::Float64;
        v.d = x;
        break;
      }
      case ft::TK_FLOAT128: {
        long double x = 0;
        check(c->get_float128_value(x, id), path);
        v.kind = Value::Kind::Float64;
        v.d = static_cast<double>(x);
        break;
      }
      case ft::TK_CHAR8: {
        char x = 0;
        check(c->get_char8_value(x, id), path);
        v.kind = Value::Kind::String;
        v.s = std::string(1, x);
        break;
      }
      case ft::TK_STRING8: {
        check(c->get_string_value(v.s, id), path);
        v.kind = Value::Kind::String;
        if (!v.s.empty() && v.s.back() == '\0') v.s.pop_back();
        break;
      }
      case ft::TK_ENUM: {
        std::uint32_t x = 0;
        check(c->get_enum_value(x, id), path);
        v.kind = Value::Kind::Enum;
        v.i = x;
        // An enumerator value the type does not define reads back as its number.
        if (c->get_enum_value(v.s, id) != ft::ReturnCode_t::RETCODE_OK || v.s.empty())
          v.s = std::to_string(x);
        break;
      }
      default:
        throw DecodeError(path + ": unsupported kind");
    }
    out.push_back(FieldValue{path, col, n.unit, std::move(v)});
  }

  // Value `id` of container `c` (a struct member, an array or sequence element).
  void value(const Node& n, ft::DynamicData* c, ft::MemberId id, const std::string& path,
             const std::string& col) {
    if (n.kind == Node::Kind::Leaf) {
      leaf(n, c, id, path, col);
      return;
    }
    ft::DynamicData* sub = c->loan_value(id);
    if (sub == nullptr) throw DecodeError(path + ": not present in the decoded data");
    try {
      walk(n, sub, path, col);
    } catch (...) {
      c->return_loaned_value(sub);
      throw;
    }
    c->return_loaned_value(sub);
  }

  void walk(const Node& n, ft::DynamicData* d, const std::string& path, const std::string& col) {
    switch (n.kind) {
      case Node::Kind::Leaf:
        leaf(n, d, MEMBER_ID_INVALID, path, col);
        return;
      case Node::Kind::Struct:
        for (std::size_t m = 0; m < n.members.size(); ++m) {
          const auto& [id, f] = n.member_ids[m];
          value(*n.members[m], d, id, joinPath(path, f), joinPath(col, f));
        }
        return;
      case Node::Kind::Array: {
        std::uint64_t total = 1;
        for (const auto dim : n.dims) total *= dim;
        for (std::uint64_t k = 0; k < total; ++k) {
          const std::string idx = arrayIndex(n, k);
          value(*n.element, d, static_cast<ft::MemberId>(k), path + idx, col + idx);
        }
        return;
      }
      case Node::Kind::Sequence: {
        const std::uint32_t count = d->get_item_count();
        if (n.bound != 0 && count > n.bound) {
          throw DecodeError(path + ": sequence length " + std::to_string(count) +
                            " exceeds its bound " + std::to_string(n.bound));
        }
        for (std::uint32_t k = 0; k < count; ++k)
          value(*n.element, d, k, path + index(k), col + "[]");
        return;
      }
    }
  }
};

}  // namespace

std::string arrayIndex(const Node& n, std::uint64_t k) {
  std::string s;
  for (std::size_t d = n.dims.size(); d-- > 0;) {
    s.insert(0, index(k % n.dims[d]));
    k /= n.dims[d];
  }
  return s;
}

void walkSample(const TypeDecoder::Impl& impl, ft::DynamicData* data,
                std::vector<FieldValue>& out) {
  Walker w{impl, out};
  w.walk(*impl.root, data, "", "");
}

}  // namespace hexapod::telemetry::detail
