#include "track_csv.hpp"

#include "csv_lines.hpp"
#include "hexapod/cli/quantity.hpp"

#include <fstream>
#include <sstream>

namespace hexapod::ctl {

namespace {

using cli::Dimension;

using Field = CsvField;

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
  CsvLines lines(in, name);
  auto at = [&](std::size_t col) { return lines.at(col); };
  std::vector<Field> fields;
  while (lines.next(fields)) {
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
    if (const std::string e = lines.countError(fields, columns.size()); !e.empty())
      throw TrackFileError(e);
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
    throw TrackFileError(name + ":" + std::to_string(lines.lineNumber()) +
                         ":1: a track needs at least two samples");
  return rows;
}

std::vector<TrackRow> readTrackCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw TrackFileError(path + ":0:0: cannot open the file");
  return parseTrackCsv(f, path);
}

}  // namespace hexapod::ctl
