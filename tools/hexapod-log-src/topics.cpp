// hexapod-log topics / fields, and the checks every verb makes of a --topic or --fields: a name
// the recording does not hold is an error listing the real ones, closest first.
#include <fmt/format.h>

#include <set>

#include "commands.hpp"

namespace hexapod::log {

namespace {

// "pose.position_m[2]" -> "pose.z": the user-frame (UserPose) and base-frame (PlatformPose)
// axis names of the project's pose types; other paths stay as they are.
struct AxisNames {
  const char* member;
  std::vector<const char*> names;
};
const AxisNames kAxes[] = {{"translation_m", {"x", "y", "z"}},
                           {"position_m", {"x", "y", "z"}},
                           {"rotation_rad", {"rx", "ry", "rz"}},
                           {"quaternion", {"qw", "qx", "qy", "qz"}}};

// The path and every struct or array it lies in: "pose", "pose.position_m", "pose.position_m[0]".
std::vector<std::string> selectable(const telemetry::TypeDecoder& dec) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& c : dec.columns()) {
    for (std::size_t i = 1; i <= c.name.size(); ++i) {
      if (i == c.name.size() || c.name[i] == '.' || c.name[i] == '[') {
        const std::string p = c.name.substr(0, i);
        if (seen.insert(p).second) out.push_back(p);
      }
    }
  }
  return out;
}

// Sequence elements are columns "extra[]"; a selection "extra[2]" selects within it.
std::string asColumn(const std::string& field) {
  std::string out;
  for (std::size_t i = 0; i < field.size(); ++i) {
    out += field[i];
    if (field[i] != '[') continue;
    std::size_t j = i + 1;
    while (j < field.size() && std::isdigit(static_cast<unsigned char>(field[j]))) ++j;
    if (j > i + 1 && j < field.size() && field[j] == ']') i = j - 1;
  }
  return out;
}

}  // namespace

std::string plotName(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::string prefix = dot == std::string::npos ? "" : path.substr(0, dot + 1);
  const std::string last = path.substr(prefix.size());
  for (const auto& a : kAxes) {
    const std::string m = a.member;
    if (last.size() != m.size() + 3 || last.compare(0, m.size(), m) != 0 || last[m.size()] != '[' ||
        last.back() != ']')
      continue;
    const int k = last[m.size() + 1] - '0';
    if (k >= 0 && k < static_cast<int>(a.names.size())) return prefix + a.names[k];
  }
  return path;
}

std::string noTopic(Recording& rec, const std::string& topic) {
  const auto topics = rec.topics();
  if (topics.count(topic)) return fmt::format("no samples of topic {} in the time range", topic);
  std::vector<std::string> names;
  names.reserve(topics.size());
  for (const auto& [n, t] : topics) names.push_back(n);
  return fmt::format("no topic '{}' in {}; its topics (closest first): {}", topic, rec.path(),
                     closestList(topic, names));
}

std::vector<std::string> checkFields(const telemetry::TypeDecoder& dec, const std::string& topic,
                                     const std::vector<std::string>& fields) {
  std::vector<std::string> resolved;
  for (const auto& given : fields) {
    std::string f = given;
    bool found = false;
    for (const auto& c : dec.columns()) {
      if (fieldSelected({f}, c.name) || fieldSelected({asColumn(f)}, c.name)) found = true;
    }
    for (const auto& c : dec.columns()) {
      if (!found && plotName(c.name) == f) {
        f = c.name;
        found = true;
      }
    }
    resolved.push_back(f);
    if (!found) {
      throw std::runtime_error(
          fmt::format("no field '{}' in {} ({}); its fields (closest first): {}", f, topic,
                      dec.typeName(), closestList(f, selectable(dec))));
    }
  }
  return resolved;
}

const telemetry::TypeDecoder& topicDecoder(Recording& rec, const std::string& topic) {
  std::string type;
  rec.forEach([&](const pb::Record& r, std::size_t, std::uint64_t) {
    if (r.has_sample() && r.sample().topic() == topic) type = r.sample().type_name();
    return type.empty();
  });
  if (type.empty()) throw std::runtime_error(noTopic(rec, topic));
  const auto* dec = rec.decoder(type);
  if (!dec) throw std::runtime_error(topic + ": " + rec.why(type));
  return *dec;
}

int topics(const Options& o) {
  Recording rec(o.path);
  const auto all = rec.topics();
  fmt::print("{:<34} {:<34} {:>9}  {:<27} {:>9}\n", "topic", "type", "samples",
             "first sample (reception)", "span s");
  for (const auto& [name, t] : all) {
    fmt::print("{:<34} {:<34} {:9}  {:<27} {:9.3f}\n", name, t.type, t.samples,
               formatTime(t.first_ns), (t.last_ns - t.first_ns) * 1e-9);
  }
  for (const auto& is : rec.issues()) fmt::print(stderr, "hexapod-log: {}\n", is.describe());
  return 0;
}

int fields(const Options& o) {
  Recording rec(o.path);
  const auto& dec = topicDecoder(rec, o.topic);
  fmt::print("{} ({}), {} fields\n", o.topic, dec.typeName(), dec.columns().size());
  fmt::print("{:<40} {:<28} {:<8} {}\n", "field", "type", "unit", "plotted as");
  for (const auto& c : dec.columns()) {
    const std::string shown = plotName(c.name);
    fmt::print("{:<40} {:<28} {:<8} {}\n", c.name, c.type + (c.sequence ? " (sequence)" : ""),
               c.unit.empty() ? "-" : c.unit, shown == c.name ? "" : shown);
  }
  return 0;
}

}  // namespace hexapod::log
