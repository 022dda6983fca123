#pragma once
// Internal to hexapod::telemetry_dds: the decoder's plan of a type (type_decoder.cpp builds it,
// decode_walk.cpp reads samples along it, type_idl.cpp writes the type back as IDL).
#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicType.h>

#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hexapod/telemetry/type_decoder.hpp"
#include "type_objects.hpp"

namespace hexapod::telemetry {

namespace detail {

namespace ft = eprosima::fastrtps::types;

/// "a.b" from a path and a member name ("b" when the path is empty): one allocation.
inline std::string joinPath(const std::string& path, const std::string& member) {
  if (path.empty()) return member;
  std::string out;
  out.reserve(path.size() + 1 + member.size());
  out.append(path).append(1, '.').append(member);
  return out;
}

struct Node {
  enum class Kind { Leaf, Struct, Array, Sequence };
  Kind kind = Kind::Leaf;
  ft::TypeKind leaf = ft::TK_NONE;                               // Leaf: TK_* of the value
  std::vector<std::pair<ft::MemberId, std::string>> member_ids;  // Struct: id, name
  std::vector<const Node*> members;                              // Struct
  std::vector<std::uint32_t> dims;                               // Array
  std::uint32_t bound = 0;                                       // Sequence (0: unbounded)
  const Node* element = nullptr;                                 // Array, Sequence
  const std::string* unit = nullptr;                             // Leaf
  std::string type;  // Leaf: IDL spelling (leafTypeName)
};

inline std::string index(std::uint64_t k) { return "[" + std::to_string(k) + "]"; }
// IDL spelling of a primitive, string or enum type (type_idl.cpp); "" for other kinds.
std::string leafTypeName(const ft::DynamicType_ptr& t);
// "[i][j]" of flat (row-major) index k of an array node.
std::string arrayIndex(const Node& n, std::uint64_t k);

}  // namespace detail

struct TypeDecoder::Impl {
  std::string name;
  std::vector<std::unique_ptr<detail::LoadedType>> types;  // kept alive: the factory has seen them
  detail::ft::DynamicType_ptr dyn;
  std::unique_ptr<detail::ft::DynamicPubSubType> pubsub;
  std::deque<detail::Node> nodes;
  std::deque<std::string> units;
  const detail::Node* root = nullptr;
  std::vector<Column> columns;

  const std::string* unitFor(const std::string& field);
  const detail::Node* plan(const detail::ft::DynamicType_ptr& t, const std::string& field,
                           std::size_t depth);
  void columnsOf(const detail::Node& n, const std::string& col, bool in_seq);
};

namespace detail {
// Appends the values of `data` (of the impl's type) to `out` along the plan.
void walkSample(const TypeDecoder::Impl& impl, ft::DynamicData* data, std::vector<FieldValue>& out);
}  // namespace detail

}  // namespace hexapod::telemetry
