#pragma once
// Internal to hexapod::telemetry_dds: checks of stored TypeObjects (type_objects.cpp).
#include <fastrtps/types/TypeIdentifier.h>
#include <fastrtps/types/TypeObject.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hexapod/telemetry/type_decoder.hpp"

namespace hexapod::telemetry::detail {

namespace ft = eprosima::fastrtps::types;

struct LoadedType {
  std::string name;
  ft::TypeIdentifier identifier;
  ft::TypeObject object;
  std::vector<const ft::TypeIdentifier*> refs;  // point into `object`
};

std::string hashKey(const ft::TypeIdentifier& id);
// The hash-named types `id` refers to (appended to refs); leaves is multiplied by its array
// sizes. Throws DecodeError for kinds outside the supported set or absurd sizes.
void identifierRefs(const ft::TypeIdentifier& id, std::vector<const ft::TypeIdentifier*>& refs,
                    std::uint64_t& leaves, std::size_t depth, const std::string& where);
void objectRefs(const ft::TypeObject& obj, std::vector<const ft::TypeIdentifier*>& refs,
                const std::string& where);

template <class T>
std::string toCdr(const T& value);
template <class T>
void fromCdr(const std::string& bytes, T& value, const std::string& where);

// Every entry parsed and checked (see type_objects.cpp); dependencies first, the type last.
std::vector<std::unique_ptr<LoadedType>> checkDefinition(const pb::TypeDefinition& def);

}  // namespace hexapod::telemetry::detail
