#include "telescope_file.hpp"

#include "csv_lines.hpp"
#include "hexapod/cli/quantity.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace hexapod::ctl {

namespace {

using cli::Dimension;

using Field = CsvField;

enum Slot { kTime, kElevation, kAzimuth, kStructure, kAmbient, kExposing, kSlots };
const char* const kNames[kSlots] = {"t", "el", "az", "structure", "ambient", "exposing"};

// A column: what it feeds, v_SI = v * factor + offset.
struct Column {
  Slot slot;
  double factor = 1, offset = 0;
};

constexpr const char* kColumns =
    "columns: t_<time> el_<angle> az_<angle> structure_<K|degC> ambient_<K|degC> exposing";

Column headerColumn(const Field& f, const std::string& where) {
  if (f.text == "exposing") return {kExposing};
  const auto us = f.text.rfind('_');
  if (us == std::string::npos || us == 0) {
    for (int i = 0; i < kSlots; ++i)
      if (f.text == kNames[i])
        throw TelescopeFileError(where + "column '" + f.text +
                                 "' has no unit (write e.g. t_s, el_deg, structure_K)");
    throw TelescopeFileError(where + "unknown column '" + f.text + "' (" + kColumns + ")");
  }
  const std::string what = f.text.substr(0, us), unit = f.text.substr(us + 1);
  int slot = -1;
  for (int i = 0; i < kExposing; ++i)
    if (what == kNames[i]) slot = i;
  if (slot < 0)
    throw TelescopeFileError(where + "unknown column '" + f.text + "' (" + kColumns + ")");
  Column c{static_cast<Slot>(slot)};
  if (slot == kStructure || slot == kAmbient) {
    if (unit == "K") return c;
    if (unit == "degC") {
      c.offset = 273.15;
      return c;
    }
    throw TelescopeFileError(where + "column '" + f.text + "': unknown unit '" + unit +
                             "' (a temperature: K, degC)");
  }
  const Dimension dim = slot == kTime ? Dimension::Time : Dimension::Angle;
  if (!cli::unitFactor(unit, dim, c.factor))
    throw TelescopeFileError(where + "column '" + f.text + "': unknown unit '" + unit + "' (" +
                             std::string(cli::dimensionName(dim)) + ": " + cli::unitList(dim) +
                             ")");
  return c;
}

}  // namespace

std::vector<TelescopeKeyframe> parseTelescopeCsv(std::istream& in, const std::string& name) {
  std::vector<Column> columns;
  std::vector<std::string> column_names;
  std::vector<TelescopeKeyframe> rows;
  bool seen[kSlots] = {};
  CsvLines lines(in, name);
  auto at = [&](std::size_t col) { return lines.at(col); };
  std::vector<Field> fields;
  while (lines.next(fields)) {
    if (columns.empty()) {
      for (const auto& f : fields) {
        const Column c = headerColumn(f, at(f.column));
        if (seen[c.slot])
          throw TelescopeFileError(at(f.column) + "column '" + f.text + "': given twice");
        seen[c.slot] = true;
        columns.push_back(c);
        column_names.push_back(f.text);
      }
      if (!seen[kTime])
        throw TelescopeFileError(at(1) + "the header has no time column (t_s, t_min, ...)");
      if (!seen[kElevation])
        throw TelescopeFileError(at(1) + "the header has no elevation column (el_deg, el_rad)");
      continue;
    }
    if (const std::string e = lines.countError(fields, columns.size()); !e.empty())
      throw TelescopeFileError(e);
    TelescopeKeyframe r;
    bool ambient = false;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const Field& f = fields[i];
      const Column& c = columns[i];
      const std::string col = " (column " + column_names[i] + ")";
      if (c.slot == kExposing) {
        if (f.text != "0" && f.text != "1")
          throw TelescopeFileError(at(f.column) + "'" + f.text + "' is not 0 or 1" + col);
        r.exposing = f.text == "1";
        continue;
      }
      double v = 0;
      if (!cli::parseNumber(f.text, v))
        throw TelescopeFileError(at(f.column) + "'" + f.text + "' is not a finite number" + col);
      v = v * c.factor + c.offset;
      switch (c.slot) {
        case kTime:
          if (v < 0) throw TelescopeFileError(at(f.column) + "negative time" + col);
          if (!rows.empty() && v <= rows.back().t)
            throw TelescopeFileError(at(f.column) +
                                     "time does not increase (previous keyframe at " +
                                     std::to_string(rows.back().t) + " s)" + col);
          r.t = v;
          break;
        case kElevation:
          if (v < -1e-12 || v > M_PI / 2 + 1e-12)
            throw TelescopeFileError(at(f.column) + "elevation " + f.text + " outside 0..90 deg" +
                                     col);
          r.elevation = std::clamp(v, 0.0, M_PI / 2);
          break;
        case kAzimuth:
          r.azimuth = v;
          break;
        case kStructure:
        case kAmbient:
          if (v < 150 || v > 350)
            throw TelescopeFileError(at(f.column) + "temperature " + f.text +
                                     " outside 150..350 K" + col);
          (c.slot == kStructure ? r.structure_temperature : r.ambient_temperature) = v;
          ambient = ambient || c.slot == kAmbient;
          break;
        default:
          break;
      }
    }
    if (!ambient) r.ambient_temperature = r.structure_temperature;
    rows.push_back(r);
  }
  if (columns.empty()) throw TelescopeFileError(name + ":1:1: empty file: no header line");
  if (rows.empty())
    throw TelescopeFileError(name + ":" + std::to_string(lines.lineNumber()) + ":1: no keyframe");
  return rows;
}

std::vector<TelescopeKeyframe> readTelescopeCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw TelescopeFileError(path + ":0:0: cannot open the file");
  return parseTelescopeCsv(f, path);
}

TelescopeKeyframe telescopeAt(const std::vector<TelescopeKeyframe>& frames, double t) {
  if (frames.empty()) return {};
  if (!(t > frames.front().t)) {
    TelescopeKeyframe k = frames.front();
    k.t = t;
    return k;
  }
  if (t >= frames.back().t) {
    TelescopeKeyframe k = frames.back();
    k.t = t;
    return k;
  }
  const auto hi = std::upper_bound(frames.begin(), frames.end(), t,
                                   [](double x, const TelescopeKeyframe& k) { return x < k.t; });
  const TelescopeKeyframe& b = *hi;
  const TelescopeKeyframe& a = *(hi - 1);
  const double w = (t - a.t) / (b.t - a.t);
  auto lerp = [w](double x, double y) { return x + w * (y - x); };
  TelescopeKeyframe k;
  k.t = t;
  k.elevation = lerp(a.elevation, b.elevation);
  k.azimuth = lerp(a.azimuth, b.azimuth);
  k.structure_temperature = lerp(a.structure_temperature, b.structure_temperature);
  k.ambient_temperature = lerp(a.ambient_temperature, b.ambient_temperature);
  k.exposing = a.exposing;
  return k;
}

}  // namespace hexapod::ctl
