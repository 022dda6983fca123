#include "report.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace hexapod::design_tool {
namespace {

std::string displayNumber(double v, const Column& c) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  const double d = v * c.scale;
  std::string out =
      std::abs(d) >= 1e7 ? fmt::format("{:.4g}", d) : fmt::format("{:.{}f}", d, c.precision);
  if (out[0] == '-' && out.find_first_not_of("-0.") == std::string::npos)
    out = out.substr(1);  // "-0.000"
  return out;
}

std::string siNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.12g}", v);
}

std::string machineName(const Column& c) {
  return c.unit.empty() || c.text ? c.name : c.name + "_" + c.unit;
}

std::string header(const Column& c) {
  if (c.text || c.display_unit.empty()) return c.name;
  return c.name + " [" + c.display_unit + "]";
}

std::string cellText(const Cell& cell, const Column& c) {
  if (const auto* s = std::get_if<std::string>(&cell)) return *s;
  return displayNumber(std::get<double>(cell), c);
}

std::string csvEscape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

void writeText(const Report& r, std::ostream& out) {
  out << "geometry: " << r.geometry << "\n";
  for (const auto& [name, sections] : r.analyses) {
    for (const Section& s : sections) {
      out << "\n== " << s.title << " ==\n";
      for (const auto& n : s.notes) out << "  " << n << "\n";
      for (const Table& t : s.tables) {
        if (!t.title.empty()) out << "\n  " << t.title << "\n";
        std::vector<std::size_t> width(t.columns.size());
        for (std::size_t c = 0; c < t.columns.size(); ++c) width[c] = header(t.columns[c]).size();
        for (const auto& row : t.rows) {
          for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
            width[c] = std::max(width[c], cellText(row[c], t.columns[c]).size());
          }
        }
        auto line = [&](const std::vector<std::string>& cells) {
          out << "  ";
          for (std::size_t c = 0; c < cells.size(); ++c) {
            const bool left = t.columns[c].text;
            const std::string pad(width[c] - cells[c].size(), ' ');
            out << (c ? "  " : "") << (left ? cells[c] + pad : pad + cells[c]);
          }
          out << "\n";
        };
        std::vector<std::string> h;
        for (const auto& c : t.columns) h.push_back(header(c));
        line(h);
        for (const auto& row : t.rows) {
          std::vector<std::string> cells;
          for (std::size_t c = 0; c < row.size(); ++c)
            cells.push_back(cellText(row[c], t.columns[c]));
          line(cells);
        }
      }
    }
  }
}

void writeCsv(const Report& r, std::ostream& out) {
  // One block per table: "# analysis: section: table" then a header (SI units in the names)
  // and the rows; blocks separated by blank lines.
  bool first = true;
  for (const auto& [name, sections] : r.analyses) {
    for (const Section& s : sections) {
      for (const Table& t : s.tables) {
        if (!first) out << "\n";
        first = false;
        out << "# " << name << ": " << s.title << (t.title.empty() ? "" : ": " + t.title) << "\n";
        for (std::size_t c = 0; c < t.columns.size(); ++c)
          out << (c ? "," : "") << machineName(t.columns[c]);
        out << "\n";
        for (const auto& row : t.rows) {
          for (std::size_t c = 0; c < row.size(); ++c) {
            out << (c ? "," : "");
            if (const auto* str = std::get_if<std::string>(&row[c])) {
              out << csvEscape(*str);
            } else {
              out << siNumber(std::get<double>(row[c]));
            }
          }
          out << "\n";
        }
      }
    }
  }
}

// Key order as written here (ordered_json); the library escapes the strings. JSON has no inf
// or NaN: the library writes them as null (the "units" note says so).
void writeJson(const Report& r, std::ostream& out) {
  using Json = nlohmann::ordered_json;
  Json analyses = Json::array();
  for (const auto& [name, sections] : r.analyses) {
    Json ss = Json::array();
    for (const Section& s : sections) {
      Json tables = Json::array();
      for (const Table& t : s.tables) {
        Json columns = Json::array();
        for (const Column& c : t.columns)
          columns.push_back({{"name", machineName(c)}, {"unit", c.unit}});
        Json rows = Json::array();
        for (const auto& row : t.rows) {
          Json cells = Json::array();
          for (const Cell& cell : row) {
            if (const auto* str = std::get_if<std::string>(&cell))
              cells.push_back(*str);
            else
              cells.push_back(std::get<double>(cell));
          }
          rows.push_back(std::move(cells));
        }
        tables.push_back(
            {{"title", t.title}, {"columns", std::move(columns)}, {"rows", std::move(rows)}});
      }
      ss.push_back({{"title", s.title}, {"notes", s.notes}, {"tables", std::move(tables)}});
    }
    analyses.push_back({{"analysis", name}, {"sections", std::move(ss)}});
  }
  const Json doc{{"geometry", r.geometry},
                 {"units", "SI (m, rad, N); non-finite values are null"},
                 {"analyses", std::move(analyses)}};
  out << doc.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
}

}  // namespace

void write(const Report& report, Format format, std::ostream& out) {
  switch (format) {
    case Format::Text:
      writeText(report, out);
      break;
    case Format::Csv:
      writeCsv(report, out);
      break;
    case Format::Json:
      writeJson(report, out);
      break;
  }
}

}  // namespace hexapod::design_tool
