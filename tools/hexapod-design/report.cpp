#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

namespace hexapod::design_tool {
namespace {

std::string displayNumber(double v, const Column& c) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  const double d = v * c.scale;
  char buf[64];
  const double a = std::abs(d);
  if (a >= 1e7) {
    std::snprintf(buf, sizeof buf, "%.4g", d);
  } else {
    std::snprintf(buf, sizeof buf, "%.*f", c.precision, d);
  }
  std::string out = buf;
  if (out[0] == '-' && out.find_first_not_of("-0.") == std::string::npos) out = out.substr(1);  // "-0.000"
  return out;
}

std::string siNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

std::string machineName(const Column& c) { return c.unit.empty() || c.text ? c.name : c.name + "_" + c.unit; }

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

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", ch);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string jsonCell(const Cell& cell) {
  if (const auto* s = std::get_if<std::string>(&cell)) return jsonString(*s);
  const double v = std::get<double>(cell);
  return std::isfinite(v) ? siNumber(v) : "null";  // JSON has no inf: null (see notes)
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
          for (std::size_t c = 0; c < row.size(); ++c) cells.push_back(cellText(row[c], t.columns[c]));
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
        for (std::size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << machineName(t.columns[c]);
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

void writeJson(const Report& r, std::ostream& out) {
  out << "{\"geometry\": " << jsonString(r.geometry) << ", \"units\": \"SI (m, rad, N); non-finite values are null\", \"analyses\": [";
  bool fa = true;
  for (const auto& [name, sections] : r.analyses) {
    out << (fa ? "" : ", ") << "{\"analysis\": " << jsonString(name) << ", \"sections\": [";
    fa = false;
    bool fs = true;
    for (const Section& s : sections) {
      out << (fs ? "" : ", ") << "{\"title\": " << jsonString(s.title) << ", \"notes\": [";
      fs = false;
      for (std::size_t i = 0; i < s.notes.size(); ++i) out << (i ? ", " : "") << jsonString(s.notes[i]);
      out << "], \"tables\": [";
      for (std::size_t ti = 0; ti < s.tables.size(); ++ti) {
        const Table& t = s.tables[ti];
        out << (ti ? ", " : "") << "{\"title\": " << jsonString(t.title) << ", \"columns\": [";
        for (std::size_t c = 0; c < t.columns.size(); ++c) {
          out << (c ? ", " : "") << "{\"name\": " << jsonString(machineName(t.columns[c]))
              << ", \"unit\": " << jsonString(t.columns[c].unit) << "}";
        }
        out << "], \"rows\": [";
        for (std::size_t ri = 0; ri < t.rows.size(); ++ri) {
          out << (ri ? ", " : "") << "[";
          for (std::size_t c = 0; c < t.rows[ri].size(); ++c) out << (c ? ", " : "") << jsonCell(t.rows[ri][c]);
          out << "]";
        }
        out << "]}";
      }
      out << "]}";
    }
    out << "]}";
  }
  out << "]}\n";
}

}  // namespace

void write(const Report& report, Format format, std::ostream& out) {
  switch (format) {
    case Format::Text: writeText(report, out); break;
    case Format::Csv: writeCsv(report, out); break;
    case Format::Json: writeJson(report, out); break;
  }
}

}  // namespace hexapod::design_tool
