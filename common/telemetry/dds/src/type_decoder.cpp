// TypeDecoder: stored TypeObjects -> DynamicType (Fast DDS), recorded CDR -> DynamicData ->
// named values. The type is flattened once into a plan (paths, units, bounds); decode() walks
// the plan and the DynamicData together.
#include <fastrtps/rtps/common/SerializedPayload.h>
#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstring>
#include <deque>
#include <map>

#include "hexapod/telemetry/type_decoder.hpp"
#include "type_objects.hpp"

namespace hexapod::telemetry {

namespace ft = eprosima::fastrtps::types;

namespace {

struct Node {
  enum class Kind { Leaf, Struct, Array, Sequence };
  Kind kind = Kind::Leaf;
  ft::TypeKind leaf = ft::TK_NONE;      // Leaf: TK_* of the value
  std::vector<std::string> enum_names;  // Leaf TK_ENUM: by value (for checks)
  std::vector<std::pair<ft::MemberId, std::string>> member_ids;  // Struct: id, name
  std::vector<const Node*> members;                              // Struct
  std::vector<std::uint32_t> dims;                               // Array
  std::uint32_t bound = 0;                                       // Sequence (0: unbounded)
  const Node* element = nullptr;                                 // Array, Sequence
  const std::string* unit = nullptr;                             // Leaf
};

std::string index(std::uint32_t k) { return "[" + std::to_string(k) + "]"; }

}  // namespace

struct TypeDecoder::Impl {
  std::string name;
  std::vector<std::unique_ptr<detail::LoadedType>> types;  // kept alive: the factory has seen them
  ft::DynamicType_ptr dyn;
  std::unique_ptr<ft::DynamicPubSubType> pubsub;
  std::deque<Node> nodes;
  std::deque<std::string> units;
  const Node* root = nullptr;
  std::vector<Column> columns;

  const std::string* unitFor(const std::string& field) {
    const std::string u = unitFromFieldName(field);
    for (const auto& s : units) {
      if (s == u) return &s;
    }
    units.push_back(u);
    return &units.back();
  }

  const Node* plan(const ft::DynamicType_ptr& t, const std::string& field, std::size_t depth) {
    if (!t) throw DecodeError(name + ": member " + field + " has no type");
    if (depth > kMaxTypeDepth)
      throw DecodeError(name + ": nested deeper than " + std::to_string(kMaxTypeDepth));
    Node n;
    const ft::TypeKind k = t->get_kind();
    switch (k) {
      case ft::TK_STRUCTURE: {
        n.kind = Node::Kind::Struct;
        std::map<ft::MemberId, ft::DynamicTypeMember*> members;
        t->get_all_members(members);
        for (const auto& [id, m] : members) {
          n.member_ids.emplace_back(id, m->get_name());
          n.members.push_back(plan(m->get_descriptor()->get_type(), m->get_name(), depth + 1));
        }
        break;
      }
      case ft::TK_ARRAY: {
        n.kind = Node::Kind::Array;
        for (std::uint32_t d = 0; d < t->get_bounds_size(); ++d) n.dims.push_back(t->get_bounds(d));
        if (n.dims.empty()) throw DecodeError(name + ": array " + field + " without dimensions");
        n.element = plan(t->get_descriptor()->get_element_type(), field, depth + 1);
        break;
      }
      case ft::TK_SEQUENCE:
        n.kind = Node::Kind::Sequence;
        n.bound = t->get_bounds(0);
        n.element = plan(t->get_descriptor()->get_element_type(), field, depth + 1);
        break;
      case ft::TK_ALIAS:
        return plan(t->get_descriptor()->get_base_type(), field, depth + 1);
      case ft::TK_BOOLEAN:
      case ft::TK_BYTE:
      case ft::TK_INT16:
      case ft::TK_INT32:
      case ft::TK_INT64:
      case ft::TK_UINT16:
      case ft::TK_UINT32:
      case ft::TK_UINT64:
      case ft::TK_FLOAT32:
      case ft::TK_FLOAT64:
      case ft::TK_FLOAT128:
      case ft::TK_CHAR8:
      case ft::TK_STRING8:
      case ft::TK_ENUM:
        n.kind = Node::Kind::Leaf;
        n.leaf = k;
        n.unit = unitFor(field);
        break;
      default:
        throw DecodeError(name + ": member " + field + " has an unsupported kind");
    }
    nodes.push_back(std::move(n));
    return &nodes.back();
  }

  void columnsOf(const Node& n, const std::string& col, bool in_seq) {
    switch (n.kind) {
      case Node::Kind::Leaf: {
        const bool numeric =
            n.leaf != ft::TK_CHAR8 && n.leaf != ft::TK_STRING8 && n.leaf != ft::TK_ENUM;
        columns.push_back({col, *n.unit, numeric, in_seq});
        return;
      }
      case Node::Kind::Struct:
        for (std::size_t m = 0; m < n.members.size(); ++m) {
          const std::string& f = n.member_ids[m].second;
          columnsOf(*n.members[m], col.empty() ? f : col + "." + f, in_seq);
        }
        return;
      case Node::Kind::Array: {
        std::uint64_t total = 1;
        for (const auto d : n.dims) total *= d;
        for (std::uint64_t k = 0; k < total; ++k)
          columnsOf(*n.element, col + arrayIndex(n, k), in_seq);
        return;
      }
      case Node::Kind::Sequence:
        columnsOf(*n.element, col + "[]", true);
        return;
    }
  }

  // "[i][j]" of flat (row-major) index k.
  static std::string arrayIndex(const Node& n, std::uint64_t k) {
    std::string s;
    for (std::size_t d = n.dims.size(); d-- > 0;) {
      s = index(static_cast<std::uint32_t>(k % n.dims[d])) + s;
      k /= n.dims[d];
    }
    return s;
  }
};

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
          value(*n.members[m], d, id, path.empty() ? f : path + "." + f,
                col.empty() ? f : col + "." + f);
        }
        return;
      case Node::Kind::Array: {
        std::uint64_t total = 1;
        for (const auto dim : n.dims) total *= dim;
        for (std::uint64_t k = 0; k < total; ++k) {
          const std::string idx = TypeDecoder::Impl::arrayIndex(n, k);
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

TypeDecoder::TypeDecoder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TypeDecoder::~TypeDecoder() = default;
const std::string& TypeDecoder::typeName() const { return impl_->name; }
const std::vector<TypeDecoder::Column>& TypeDecoder::columns() const { return impl_->columns; }

void TypeDecoder::announceIn(eprosima::fastdds::dds::TopicDataType& type) const {
  const auto& top = *impl_->types.back();
  eprosima::fastdds::dds::TypeIdV1 id;
  id.m_type_identifier = top.identifier;
  eprosima::fastdds::dds::TypeObjectV1 obj;
  obj.m_type_object = top.object;
  type.auto_fill_type_object(false);
  type.type_identifier(id);
  type.type_object(obj);
}

std::unique_ptr<TypeDecoder> TypeDecoder::load(const pb::TypeDefinition& def) {
  auto impl = std::make_unique<Impl>();
  impl->name = def.type_name();
  impl->types = detail::checkDefinition(def);
  auto* factory = ft::TypeObjectFactory::get_instance();
  // Checked above: every reference is one of these, named by the hash of its bytes, so what
  // the factory resolves while building is exactly what was checked.
  for (const auto& t : impl->types) {
    factory->add_type_object(t->name, &t->identifier, &t->object);
    // Fast DDS 2.9 names an array or sequence of a named type (an enum, a struct) through the
    // element's *minimal* identifier, and dereferences a null one when it has none (a process
    // that registered only complete types: this one). The same hash under EK_MINIMAL gives it
    // a name to find; the objects are looked up through the complete identifiers.
    if (factory->get_type_identifier(t->name, false) == nullptr) {
      ft::TypeIdentifier alias;
      alias._d(ft::EK_MINIMAL);
      std::memcpy(alias.equivalence_hash(), t->identifier.equivalence_hash(), 14);
      factory->add_type_identifier(t->name, &alias);
    }
  }
  const auto& top = *impl->types.back();
  if (top.object.complete()._d() != ft::TK_STRUCTURE)
    throw DecodeError(impl->name + ": not a struct");
  impl->dyn = factory->build_dynamic_type(impl->name, &top.identifier, &top.object);
  if (!impl->dyn)
    throw DecodeError(impl->name +
                      ": Fast DDS cannot build a dynamic type from the stored type objects");
  impl->root = impl->plan(impl->dyn, "", 0);
  impl->columnsOf(*impl->root, "", false);
  impl->pubsub = std::make_unique<ft::DynamicPubSubType>(impl->dyn);
  return std::unique_ptr<TypeDecoder>(new TypeDecoder(std::move(impl)));
}

void TypeDecoder::decode(const std::uint8_t* data, std::size_t size,
                         std::vector<FieldValue>& out) const {
  out.clear();
  if (size < 4)
    throw DecodeError("payload of " + std::to_string(size) +
                      " bytes is shorter than its encapsulation header");
  // Plain CDR only (0x0000 big endian, 0x0001 little endian), what Fast DDS 2.9 writes.
  if (data[0] != 0 || data[1] > 1) {
    char b[64];
    std::snprintf(b, sizeof b, "unsupported encapsulation 0x%02x%02x at byte 0", data[0], data[1]);
    throw DecodeError(b);
  }
  if (size > (64u << 20)) throw DecodeError("payload of " + std::to_string(size) + " bytes");
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  auto* dd = ft::DynamicDataFactory::get_instance()->create_data(impl_->dyn);
  if (dd == nullptr) throw DecodeError("cannot create data of type " + impl_->name);
  struct Release {
    ft::DynamicData* d;
    ~Release() { ft::DynamicDataFactory::get_instance()->delete_data(d); }
  } release{dd};
  bool ok = false;
  try {
    ok = impl_->pubsub->deserialize(&payload, dd);
  } catch (const std::exception& e) {
    throw DecodeError("payload of " + std::to_string(size) + " bytes does not decode as " +
                      impl_->name + " (" + e.what() + ")");
  }
  if (!ok) {
    throw DecodeError("payload of " + std::to_string(size) + " bytes is too short for type " +
                      impl_->name);
  }
  Walker w{*impl_, out};
  w.walk(*impl_->root, dd, "", "");
}

}  // namespace hexapod::telemetry
