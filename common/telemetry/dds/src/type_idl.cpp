// TypeDecoder::idl(): the decoded type written back as OMG IDL 4 text, for tools that read IDL
// (MCAP's `omgidl` schema encoding: Foxglove, PlotJuggler). Recordings store TypeObjects, not
// IDL, so the text is rebuilt from the DynamicType: named types (structs, enums, typedefs) are
// defined before their first use, each in its modules; anonymous ones (arrays, sequences,
// bounded strings) are written inline. A struct's base members are written as its own first
// members (the same CDR layout), since IDL readers outside DDS rarely know inheritance.
// Names are the stored ones: Fast DDS 2.9's generated TypeObjects name an enum without its
// module (hexapod::msg::Health refers to "LifecycleState"), so such an enum is written at
// global scope and referred to that way, which is what the stored type says.
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>

#include <fmt/format.h>

#include <map>
#include <set>

#include "decoder_plan.hpp"

namespace hexapod::telemetry {

namespace {

namespace ft = eprosima::fastrtps::types;

std::vector<std::string> scopes(const std::string& name) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (std::size_t p; (p = name.find("::", at)) != std::string::npos; at = p + 2)
    out.push_back(name.substr(at, p - at));
  out.push_back(name.substr(at));
  return out;
}

struct IdlWriter {
  std::string text;
  std::vector<std::string> open;  // modules open now
  std::set<std::string> defined;

  void enter(const std::vector<std::string>& modules) {
    std::size_t keep = 0;
    while (keep < open.size() && keep < modules.size() && open[keep] == modules[keep]) ++keep;
    while (open.size() > keep) {
      open.pop_back();
      text += std::string(2 * open.size(), ' ') + "};\n";
    }
    for (std::size_t k = keep; k < modules.size(); ++k) {
      text += std::string(2 * open.size(), ' ') + "module " + modules[k] + " {\n";
      open.push_back(modules[k]);
    }
  }

  // The type specifier of `t` (defining the named types it uses first) and the array suffix
  // its declarator takes ("[3][2]").
  std::string spec(const ft::DynamicType_ptr& t, std::string& suffix, std::size_t depth) {
    if (!t || depth > kMaxTypeDepth) throw DecodeError("idl: type nested too deep or missing");
    if (std::string leaf = detail::leafTypeName(t); !leaf.empty()) {
      if (t->get_kind() == ft::TK_ENUM) define(t, depth + 1);
      return leaf;
    }
    switch (t->get_kind()) {
      case ft::TK_SEQUENCE: {
        std::string inner_suffix;
        std::string e = spec(t->get_descriptor()->get_element_type(), inner_suffix, depth + 1);
        // An element that is itself an array needs a typedef in IDL; none of the supported
        // types has one (the checker refuses it), so the element's suffix is always empty here.
        if (!inner_suffix.empty()) throw DecodeError("idl: sequence of arrays");
        const std::uint32_t b = t->get_bounds(0);
        return "sequence<" + e + (b && b != ft::BOUND_UNLIMITED ? ", " + std::to_string(b) : "") +
               ">";
      }
      case ft::TK_ARRAY: {
        for (std::uint32_t d = 0; d < t->get_bounds_size(); ++d)
          suffix += "[" + std::to_string(t->get_bounds(d)) + "]";
        std::string inner_suffix;
        std::string e = spec(t->get_descriptor()->get_element_type(), inner_suffix, depth + 1);
        suffix += inner_suffix;
        return e;
      }
      case ft::TK_STRUCTURE:
      case ft::TK_ALIAS:
        define(t, depth + 1);
        return t->get_name();
      default:
        throw DecodeError("idl: " + t->get_name() + " has an unsupported kind");
    }
  }

  void define(const ft::DynamicType_ptr& t, std::size_t depth) {
    const std::string name = t->get_name();
    if (defined.count(name)) return;
    defined.insert(name);
    std::string body;
    const auto kind = t->get_kind();
    std::vector<std::string> sc = scopes(name);
    const std::string local = sc.back();
    sc.pop_back();
    if (kind == ft::TK_ALIAS) {
      std::string suffix;
      const std::string base = spec(t->get_descriptor()->get_base_type(), suffix, depth + 1);
      body = "typedef " + base + " " + local + suffix + ";\n";
    } else {
      std::map<ft::MemberId, ft::DynamicTypeMember*> members;
      t->get_all_members(members);
      if (kind == ft::TK_ENUM) {
        body = "enum " + local + " {\n";
        std::uint32_t expected = 0;
        for (const auto& [id, m] : members) {
          // An enumerator whose value is not its position keeps its value.
          const std::string value = id == expected ? "" : "@value(" + std::to_string(id) + ") ";
          expected = id + 1;
          body += "  " + value + m->get_name() + ",\n";
        }
        if (!members.empty()) body.erase(body.size() - 2, 1);  // no comma after the last
        body += "};\n";
      } else {
        body = "struct " + local + " {\n";
        for (const auto& [id, m] : members) {
          std::string suffix;
          const std::string s = spec(m->get_descriptor()->get_type(), suffix, depth + 1);
          const std::string key = m->get_descriptor()->annotation_is_key() ? "@key " : "";
          body += fmt::format("  {}{} {}{};\n", key, s, m->get_name(), suffix);
        }
        body += "};\n";
      }
    }
    // Dependencies were written by spec() above; now this type, inside its modules.
    enter(sc);
    const std::string indent(2 * open.size(), ' ');
    std::size_t at = 0;
    for (std::size_t nl; (nl = body.find('\n', at)) != std::string::npos; at = nl + 1)
      text += indent + body.substr(at, nl - at + 1);
  }
};

}  // namespace

std::string detail::leafTypeName(const ft::DynamicType_ptr& t) {
  switch (t->get_kind()) {
    case ft::TK_BOOLEAN:
      return "boolean";
    case ft::TK_BYTE:
      return "octet";
    case ft::TK_INT16:
      return "short";
    case ft::TK_INT32:
      return "long";
    case ft::TK_INT64:
      return "long long";
    case ft::TK_UINT16:
      return "unsigned short";
    case ft::TK_UINT32:
      return "unsigned long";
    case ft::TK_UINT64:
      return "unsigned long long";
    case ft::TK_FLOAT32:
      return "float";
    case ft::TK_FLOAT64:
      return "double";
    case ft::TK_FLOAT128:
      return "long double";
    case ft::TK_CHAR8:
      return "char";
    case ft::TK_STRING8: {
      const std::uint32_t b = t->get_bounds_size() ? t->get_bounds(0) : 0;
      return b != ft::BOUND_UNLIMITED ? "string<" + std::to_string(b) + ">" : "string";
    }
    case ft::TK_ENUM:
      return t->get_name();
    default:
      return "";
  }
}

std::string TypeDecoder::idl() const {
  IdlWriter w;
  w.define(impl_->dyn, 0);
  w.enter({});
  return w.text;
}

}  // namespace hexapod::telemetry
