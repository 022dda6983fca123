// TypeObjects in recordings: writing them from Fast DDS's TypeObjectFactory, and checking what a
// file claims before Fast DDS sees it (type_decoder.hpp). Fast DDS 2.9 trusts its TypeObjects:
// an unresolved reference, a cycle or an absurd array bound in a file would reach
// build_dynamic_type() and DynamicData unchecked, so every one is refused here first.
#include "type_objects.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <fastrtps/utils/md5.h>

#include <cstring>
#include <map>
#include <set>

namespace hexapod::telemetry::detail {

namespace ft = eprosima::fastrtps::types;
namespace fc = eprosima::fastcdr;

namespace {

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%02x", static_cast<unsigned>(v));
  return b;
}

bool isPrimitive(std::uint8_t d) {
  return (d >= ft::TK_BOOLEAN && d <= ft::TK_FLOAT128) || d == ft::TK_CHAR8;
}

// Multiplies `n` into `total`, refusing more than kMaxDecodedValues leaves.
void multiply(std::uint64_t& total, std::uint64_t n, const std::string& where) {
  if (n == 0) throw DecodeError(where + ": array dimension 0");
  if (total > kMaxDecodedValues / n) {
    throw DecodeError(where + ": arrays of more than " + std::to_string(kMaxDecodedValues) +
                      " values");
  }
  total *= n;
}

}  // namespace

std::string hashKey(const ft::TypeIdentifier& id) {
  return std::string(reinterpret_cast<const char*>(id.equivalence_hash()), 14);
}

void identifierRefs(const ft::TypeIdentifier& id, std::vector<const ft::TypeIdentifier*>& refs,
                    std::uint64_t& leaves, std::size_t depth, const std::string& where) {
  if (depth > kMaxTypeDepth)
    throw DecodeError(where + ": nested deeper than " + std::to_string(kMaxTypeDepth));
  const std::uint8_t d = id._d();
  if (isPrimitive(d) || d == ft::TI_STRING8_SMALL || d == ft::TI_STRING8_LARGE) return;
  const ft::TypeIdentifier* element = nullptr;
  switch (d) {
    case ft::TI_PLAIN_SEQUENCE_SMALL:
      element = id.seq_sdefn().element_identifier();
      break;
    case ft::TI_PLAIN_SEQUENCE_LARGE:
      element = id.seq_ldefn().element_identifier();
      break;
    case ft::TI_PLAIN_ARRAY_SMALL:
      if (id.array_sdefn().array_bound_seq().empty())
        throw DecodeError(where + ": array without dimensions");
      for (const auto b : id.array_sdefn().array_bound_seq()) multiply(leaves, b, where);
      element = id.array_sdefn().element_identifier();
      break;
    case ft::TI_PLAIN_ARRAY_LARGE:
      if (id.array_ldefn().array_bound_seq().empty())
        throw DecodeError(where + ": array without dimensions");
      for (const auto b : id.array_ldefn().array_bound_seq()) multiply(leaves, b, where);
      element = id.array_ldefn().element_identifier();
      break;
    case ft::EK_COMPLETE:
      refs.push_back(&id);
      return;
    default:
      throw DecodeError(where + ": unsupported type identifier kind " + hex(d));
  }
  if (element == nullptr) throw DecodeError(where + ": collection without element type");
  identifierRefs(*element, refs, leaves, depth + 1, where);
}

void objectRefs(const ft::TypeObject& obj, std::vector<const ft::TypeIdentifier*>& refs,
                const std::string& where) {
  if (obj._d() != ft::EK_COMPLETE) throw DecodeError(where + ": not a complete type object");
  const auto& c = obj.complete();
  std::uint64_t leaves = 1;
  switch (c._d()) {
    case ft::TK_STRUCTURE: {
      const auto& base = c.struct_type().header().base_type();
      if (base._d() != ft::TK_NONE) identifierRefs(base, refs, leaves, 1, where + " (base)");
      const auto& members = c.struct_type().member_seq();
      if (members.empty()) throw DecodeError(where + ": struct without members");
      for (const auto& m : members) {
        std::uint64_t l = 1;
        identifierRefs(m.common().member_type_id(), refs, l, 1, where + "." + m.detail().name());
      }
      return;
    }
    case ft::TK_ENUM:
      if (c.enumerated_type().literal_seq().empty())
        throw DecodeError(where + ": enum without literals");
      return;
    case ft::TK_ALIAS:
      identifierRefs(c.alias_type().body().common().related_type(), refs, leaves, 1, where);
      return;
    default:
      throw DecodeError(where + ": unsupported type kind " + hex(c._d()));
  }
}

std::string hashOf(const std::string& object_bytes) {
  MD5 md5;
  md5.update(object_bytes.data(), static_cast<std::uint32_t>(object_bytes.size()));
  md5.finalize();
  return std::string(reinterpret_cast<const char*>(md5.digest), 14);
}

template <class T>
std::string toCdr(const T& value) {
  std::vector<char> buf(T::getCdrSerializedSize(value) + 64);
  fc::FastBuffer fb(buf.data(), buf.size());
  fc::Cdr cdr(fb, fc::Cdr::LITTLE_ENDIANNESS, fc::Cdr::DDS_CDR);
  value.serialize(cdr);
  return std::string(buf.data(), cdr.getSerializedDataLength());
}

template <class T>
void fromCdr(const std::string& bytes, T& value, const std::string& where) {
  if (bytes.empty()) throw DecodeError(where + ": empty");
  if (bytes.size() > kMaxTypeObjectBytes) {
    throw DecodeError(where + ": " + std::to_string(bytes.size()) + " bytes (more than " +
                      std::to_string(kMaxTypeObjectBytes) + ")");
  }
  std::vector<char> buf(bytes.begin(), bytes.end());
  fc::FastBuffer fb(buf.data(), buf.size());
  fc::Cdr cdr(fb, fc::Cdr::LITTLE_ENDIANNESS, fc::Cdr::DDS_CDR);
  try {
    value.deserialize(cdr);
  } catch (const fc::exception::Exception& e) {
    throw DecodeError(where + ": malformed at byte " +
                      std::to_string(cdr.getSerializedDataLength()) + " of " +
                      std::to_string(bytes.size()) + " (" + e.what() + ")");
  } catch (const std::exception& e) {
    throw DecodeError(where + ": malformed at byte " +
                      std::to_string(cdr.getSerializedDataLength()) + " of " +
                      std::to_string(bytes.size()) + " (" + e.what() + ")");
  }
}

template std::string toCdr<ft::TypeObject>(const ft::TypeObject&);
template std::string toCdr<ft::TypeIdentifier>(const ft::TypeIdentifier&);
template void fromCdr<ft::TypeObject>(const std::string&, ft::TypeObject&, const std::string&);
template void fromCdr<ft::TypeIdentifier>(const std::string&, ft::TypeIdentifier&,
                                          const std::string&);

std::vector<std::unique_ptr<LoadedType>> checkDefinition(const pb::TypeDefinition& def) {
  const std::string& name = def.type_name();
  if (def.type_objects_size() == 0) {
    throw DecodeError(name +
                      ": no type objects (recorded by an older recorder, format 1: IDL text only)");
  }
  if (static_cast<std::size_t>(def.type_objects_size()) > kMaxTypeEntries) {
    throw DecodeError(name + ": " + std::to_string(def.type_objects_size()) +
                      " type objects (more than " + std::to_string(kMaxTypeEntries) + ")");
  }
  std::vector<std::unique_ptr<LoadedType>> types;
  std::map<std::string, std::size_t> by_hash;
  for (int k = 0; k < def.type_objects_size(); ++k) {
    const auto& e = def.type_objects(k);
    const std::string where =
        name + ": type object " + std::to_string(k) + " (" + e.type_name() + ")";
    auto t = std::make_unique<LoadedType>();
    t->name = e.type_name();
    if (t->name.empty() || t->name.size() > 256) throw DecodeError(where + ": bad type name");
    fromCdr(e.identifier(), t->identifier, where + ": identifier");
    fromCdr(e.object(), t->object, where + ": object");
    if (t->identifier._d() != ft::EK_COMPLETE)
      throw DecodeError(where + ": identifier is not a complete hash");
    // The hash ties the identifier to this object's bytes: a damaged object, or one that is
    // not the type its identifier names, is refused before any other type can refer to it.
    if (hashOf(e.object()) != hashKey(t->identifier))
      throw DecodeError(where + ": identifier hash does not match the object");
    objectRefs(t->object, t->refs, where);
    if (!by_hash.emplace(hashKey(t->identifier), types.size()).second)
      throw DecodeError(where + ": stored twice");
    types.push_back(std::move(t));
  }
  // Every reference resolved inside the definition, and no cycles (depth-first, colours).
  std::vector<int> colour(types.size(), 0);
  std::vector<std::size_t> order;
  std::function<void(std::size_t, std::size_t)> visit = [&](std::size_t i, std::size_t depth) {
    if (colour[i] == 2) return;
    if (colour[i] == 1) throw DecodeError(name + ": type " + types[i]->name + " refers to itself");
    if (depth > kMaxTypeDepth)
      throw DecodeError(name + ": nested deeper than " + std::to_string(kMaxTypeDepth));
    colour[i] = 1;
    for (const auto* r : types[i]->refs) {
      auto it = by_hash.find(hashKey(*r));
      if (it == by_hash.end()) {
        throw DecodeError(name + ": type " + types[i]->name +
                          " refers to a type that is not stored with it");
      }
      visit(it->second, depth + 1);
    }
    colour[i] = 2;
    order.push_back(i);
  };
  visit(0, 0);
  // Dependencies first, the type itself last.
  std::vector<std::unique_ptr<LoadedType>> sorted;
  sorted.reserve(order.size());
  for (const auto i : order) sorted.push_back(std::move(types[i]));
  return sorted;
}

}  // namespace hexapod::telemetry::detail

namespace hexapod::telemetry {

bool describeType(const std::string& type_name, pb::TypeDefinition& out, std::string* why) {
  namespace ft = eprosima::fastrtps::types;
  auto* factory = ft::TypeObjectFactory::get_instance();
  out.Clear();
  out.set_type_name(type_name);
  const ft::TypeIdentifier* id = factory->get_type_identifier(type_name, true);
  const ft::TypeObject* obj = id ? factory->get_type_object(id) : nullptr;
  if (id == nullptr || obj == nullptr || id->_d() != ft::EK_COMPLETE) {
    if (why)
      *why = "type " + type_name + " is not registered (complete) in Fast DDS's TypeObjectFactory";
    return false;
  }
  try {
    // Breadth-first over the references; each type stored once.
    std::vector<std::pair<std::string, const ft::TypeIdentifier*>> todo{{type_name, id}};
    std::set<std::string> seen{detail::hashKey(*id)};
    for (std::size_t k = 0; k < todo.size(); ++k) {
      const ft::TypeObject* o = factory->get_type_object(todo[k].second);
      if (o == nullptr) throw DecodeError("no type object for " + todo[k].first);
      auto* e = out.add_type_objects();
      e->set_type_name(todo[k].first);
      e->set_identifier(detail::toCdr(*todo[k].second));
      e->set_object(detail::toCdr(*o));
      std::vector<const ft::TypeIdentifier*> refs;
      detail::objectRefs(*o, refs, todo[k].first);
      for (const auto* r : refs) {
        if (seen.insert(detail::hashKey(*r)).second)
          todo.emplace_back(factory->get_type_name(r), r);
      }
    }
    detail::checkDefinition(out);  // what a reader will check: refuse to write what cannot be read
  } catch (const DecodeError& e) {
    if (why) *why = e.what();
    out.clear_type_objects();
    return false;
  }
  return true;
}

}  // namespace hexapod::telemetry
