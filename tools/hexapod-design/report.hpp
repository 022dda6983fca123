#pragma once
// Tables for people (display units: mm, um, deg, labelled) and machines (SI, CSV / JSON).
#include <iosfwd>
#include <string>
#include <variant>
#include <vector>

namespace hexapod::design_tool {

/// A column: values are stored in SI (`unit`); people see value * scale in `display_unit`.
struct Column {
  std::string name;          ///< machine name, e.g. "length" (CSV header "length_m")
  std::string unit;          ///< SI unit ("m", "rad", "N", "" for none or text)
  double scale = 1.0;        ///< SI -> display
  std::string display_unit;  ///< e.g. "mm"
  int precision = 3;         ///< decimals shown to people
  bool text = false;         ///< a label column

  static Column label(std::string name) {
    Column c;
    c.name = std::move(name);
    c.text = true;
    return c;
  }
  static Column number(std::string name, std::string unit, double scale, std::string display_unit,
                       int precision) {
    Column c;
    c.name = std::move(name);
    c.unit = std::move(unit);
    c.scale = scale;
    c.display_unit = std::move(display_unit);
    c.precision = precision;
    return c;
  }
};

using Cell = std::variant<double, std::string>;

struct Table {
  std::string title;
  std::vector<Column> columns;
  std::vector<std::vector<Cell>> rows;
  void add(std::vector<Cell> row) { rows.push_back(std::move(row)); }
};

struct Section {
  std::string title;
  std::vector<std::string> notes;  ///< one line each, for people and machines alike
  std::vector<Table> tables;
};

struct Report {
  std::string geometry;                                                ///< file
  std::vector<std::pair<std::string, std::vector<Section>>> analyses;  ///< name, sections
};

enum class Format { Text, Csv, Json };

void write(const Report& report, Format format, std::ostream& out);

}  // namespace hexapod::design_tool
