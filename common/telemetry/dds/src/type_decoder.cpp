// TypeDecoder: stored TypeObjects -> DynamicType (Fast DDS), recorded CDR -> DynamicData ->
// named values. The type is flattened once into a plan (decoder_plan.hpp: paths, units, bounds);
// decode() walks the plan and the DynamicData together (decode_walk.cpp); idl() writes the type
// back as IDL text (type_idl.cpp).
#include <fastrtps/rtps/common/SerializedPayload.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstring>
#include <map>

#include "decoder_plan.hpp"
#include "hexapod/telemetry/type_decoder.hpp"

namespace hexapod::telemetry {

namespace ft = eprosima::fastrtps::types;
using detail::Node;

const std::string* TypeDecoder::Impl::unitFor(const std::string& field) {
  const std::string u = unitFromFieldName(field);
  for (const auto& s : units) {
    if (s == u) return &s;
  }
  units.push_back(u);
  return &units.back();
}

const Node* TypeDecoder::Impl::plan(const ft::DynamicType_ptr& t, const std::string& field,
                                    std::size_t depth) {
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
      n.type = detail::leafTypeName(t);
      break;
    default:
      throw DecodeError(name + ": member " + field + " has an unsupported kind");
  }
  nodes.push_back(std::move(n));
  return &nodes.back();
}

void TypeDecoder::Impl::columnsOf(const Node& n, const std::string& col, bool in_seq) {
  switch (n.kind) {
    case Node::Kind::Leaf: {
      const bool numeric =
          n.leaf != ft::TK_CHAR8 && n.leaf != ft::TK_STRING8 && n.leaf != ft::TK_ENUM;
      columns.push_back({col, *n.unit, numeric, in_seq, n.type});
      return;
    }
    case Node::Kind::Struct:
      for (std::size_t m = 0; m < n.members.size(); ++m) {
        const std::string& f = n.member_ids[m].second;
        columnsOf(*n.members[m], detail::joinPath(col, f), in_seq);
      }
      return;
    case Node::Kind::Array: {
      std::uint64_t total = 1;
      for (const auto d : n.dims) total *= d;
      for (std::uint64_t k = 0; k < total; ++k)
        columnsOf(*n.element, col + detail::arrayIndex(n, k), in_seq);
      return;
    }
    case Node::Kind::Sequence:
      columnsOf(*n.element, col + "[]", true);
      return;
  }
}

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
  detail::walkSample(*impl_, dd, out);
}

}  // namespace hexapod::telemetry
