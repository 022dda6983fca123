#include "track_csv.hpp"

#include "hexapod/cli/quantity.hpp"

#include <fstream>
#include <sstream>

namespace hexapod::ctl {

namespace {

using cli::Dimension;

struct Field {
  std::string text;
  std::size_t column;  // 1-based character column of the field's first non-blank character
};

std::vector<Field> split(const std::string& line) {
  std::vector<Field> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(',', start);
    std::string f = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::size_t b = f.find_first_not_of(" \t\r");
    std::size_t e = f.find_last_not_of(" \t\r");
    const std::size_t col = start + (b == std::string::npos ? 0 : b) + 1;
    out.push_back({b == std::string::npos ? std::string() : f.substr(b, e - b + 1), col});
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

// What a header column feeds: index 0 = time, 1..3 = x y z, 4..6 = rx ry rz; and its factor.
struct Column {
  int slot;
  double factor;
};

Column headerColumn(const Field& f, const std::string& where) {
  const auto us = f.text.rfind('_');
  if (us == std::string::npos || us == 0)
    throw TrackFileError(where + "column '" + f.text +
                         "' has no unit (write e.g. t_s, x_mm, rz_deg)");
  const std::string axis = f.text.substr(0, us), unit = f.text.substr(us + 1);
  static const char* names[] = {"t", "x", "y", "z", "rx", "ry", "rz"};
  int slot = -1;
  for (int i = 0; i < 7; ++i)
    if (axis == names[i]) slot = i;
  if (slot < 0)
    throw TrackFileError(where + "unknown column '" + f.text +
                         "' (columns: t x y z rx ry rz, each _unit)");
  double factor = 0;
  const Dimension dim = slot == 0   ? Dimension::Time
                        : slot <= 3 ? Dimension::Length
                                    : Dimension::Angle;
  if (!cli::unitFactor(unit, dim, factor))
    throw TrackFileError(where + "column '" + f.text + "': unknown unit '" + unit + "' (" +
                         std::string(cli::dimensionName(dim)) + ": " + cli::unitList(dim) + ")");
  return {slot, factor};
}

}  // namespace

std::vector<TrackRow> parseTrackCsv(std::istream& in, const std::string& name) {
  std::vector<Column> columns;
  std::vector<std::string> column_names;
  std::vector<TrackRow> rows;
  std::string line;
  std::size_t line_no = 0;
  auto at = [&](std::size_t col) {
    return name + ":" + std::to_string(line_no) + ":" + std::to_string(col) + ": ";
  };
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto fields = split(line);
    if (columns.empty()) {
      bool seen[7] = {};
      for (const auto& f : fields) {
        const Column c = headerColumn(f, at(f.column));
        if (seen[c.slot])
          throw TrackFileError(at(f.column) + "column '" + f.text + "': that axis is given twice");
        seen[c.slot] = true;
        columns.push_back(c);
        column_names.push_back(f.text);
      }
      if (!seen[0]) throw TrackFileError(at(1) + "the header has no time column (t_s or t_ms)");
      continue;
    }
    if (fields.size() != columns.size())
      throw TrackFileError(
          at(fields.size() > columns.size() ? fields[columns.size()].column : line.size() + 1) +
          std::to_string(fields.size()) + " fields, the header has " +
          std::to_string(columns.size()));
    TrackRow r;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double v = 0;
      if (!cli::parseNumber(fields[i].text, v))
        throw TrackFileError(at(fields[i].column) + "'" + fields[i].text +
                             "' is not a finite number (column " + column_names[i] + ")");
      v *= columns[i].factor;
      const int s = columns[i].slot;
      if (s == 0)
        r.t = v;
      else if (s <= 3)
        r.translation[s - 1] = v;
      else
        r.rotation[s - 4] = v;
    }
    const std::size_t tcol = [&] {
      for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i].slot == 0) return fields[i].column;
      return std::size_t{1};
    }();
    if (r.t < 0) throw TrackFileError(at(tcol) + "negative time");
    if (!rows.empty() && r.t <= rows.back().t)
      throw TrackFileError(at(tcol) + "time does not increase (previous sample at " +
                           std::to_string(rows.back().t) + " s)");
    rows.push_back(r);
  }
  if (columns.empty()) throw TrackFileError(name + ":1:1: empty file: no header line");
  if (rows.size() < 2)
    throw TrackFileError(name + ":" + std::to_string(line_no) +
                         ":1: a track needs at least two samples");
  return rows;
}

std::vector<TrackRow> readTrackCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw TrackFileError(path + ":0:0: cannot open the file");
  return parseTrackCsv(f, path);
}

}  // namespace hexapod::ctl
