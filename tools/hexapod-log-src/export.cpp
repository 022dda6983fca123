// hexapod-log export: one topic to CSV or JSON lines with decoded fields.
#include <fmt/format.h>
#include <fnmatch.h>
#include <unistd.h>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hexapod/telemetry/gaps.hpp"

namespace hexapod::log {

namespace {

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

using Json = nlohmann::ordered_json;  // keys in the order written: the fields' order

Json jsonValue(const telemetry::Value& v) {
  using K = telemetry::Value::Kind;
  switch (v.kind) {
    case K::String:
    case K::Enum:
      return v.s;
    case K::Float32:
      // The float's own shortest text read back as a double, so 0.1f is written 0.1 and not
      // 0.10000000149011612; non-finite values become null (the library's rule).
      return std::isfinite(v.d) ? Json(std::strtod(v.text().c_str(), nullptr)) : Json(nullptr);
    case K::Float64:
      return std::isfinite(v.d) ? Json(v.d) : Json(nullptr);
    case K::Int:
      return v.i;
    case K::UInt:
      return v.u;
    case K::Bool:
      return v.u != 0;
  }
  return nullptr;
}

std::string dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

std::string hex(const std::string& bytes) {
  static const char* d = "0123456789abcdef";
  std::string o;
  o.reserve(bytes.size() * 2);
  for (unsigned char c : bytes) {
    o += d[c >> 4];
    o += d[c & 15];
  }
  return o;
}

std::string seconds(double s) {
  char b[64];
  auto r = std::to_chars(b, b + sizeof b, s);
  return std::string(b, r.ptr);
}

}  // namespace

int exportTopic(const Options& given) {
  Options o = given;
  if (o.format == "mcap") return exportMcap(o);
  if (o.topic.empty()) {
    fmt::print(stderr, "hexapod-log export: --topic is required for --format {}\n", o.format);
    return 2;
  }
  if (o.format != "csv" && o.format != "jsonl") {
    fmt::print(stderr, "hexapod-log export: --format must be csv, jsonl or mcap\n");
    return 2;
  }
  Recording rec(o.path);
  std::ofstream file;
  std::ostream* out = &std::cout;
  if (!o.output.empty() && o.output != "-") {
    file.open(o.output);
    if (!file) {
      fmt::print(stderr, "hexapod-log export: cannot write {}\n", o.output);
      return 1;
    }
    out = &file;
  }
  const bool csv = o.format == "csv";
  const telemetry::TypeDecoder* dec = nullptr;
  bool have_type = false, header_done = false;
  std::vector<std::string> columns;  // decoded field columns (CSV)
  std::map<std::string, std::size_t> column_index;
  std::vector<telemetry::FieldValue> values;
  std::vector<std::string> row;
  std::uint64_t written = 0, decode_errors = 0;
  std::string first_decode_error;
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  bool progress_shown = false;
  const bool tty = ::isatty(2);

  rec.forEachSample(
      o.range,
      [&](const std::string& topic) {
        // A pattern with '*' ("hexapod/Health/*": every service's Health) takes every topic it
        // matches; they must share a type (the first sample's decodes them all).
        return topic == o.topic || (o.topic.find('*') != std::string::npos &&
                                    ::fnmatch(o.topic.c_str(), topic.c_str(), 0) == 0);
      },
      [&](const pb::Sample& s, double t) {
        if (!have_type) {
          have_type = true;
          dec = rec.decoder(s.type_name());
          if (!dec) {
            fmt::print(stderr, "hexapod-log export: {}: {}; exporting raw payloads (hex)\n",
                       o.topic, rec.why(s.type_name()));
          } else {
            o.fields = checkFields(*dec, o.topic, o.fields);
          }
        }
        bool ok = true;
        if (dec) {
          try {
            dec->decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()),
                        s.payload().size(), values);
          } catch (const std::exception& e) {
            ok = false;
            if (!decode_errors++) first_decode_error = rec.where() + ": " + e.what();
          }
        }
        if (!header_done) {
          header_done = true;
          if (csv) {
            std::string h = "time_s,reception_ns,source_ns,writer,sequence";
            if (dec) {
              // Columns from the type: fixed arrays expanded, a sequence in one cell (values
              // separated by spaces), so every row has the same columns.
              for (const auto& c : dec->columns()) {
                if (!fieldSelected(o.fields, c.name)) continue;
                column_index[c.name] = columns.size();
                columns.push_back(c.name);
                std::string name = c.name;
                if (o.units && !c.unit.empty()) name += " (" + c.unit + ")";
                h += "," + csvCell(name);
              }
            } else {
              h += ",payload_hex";
            }
            *out << h << '\n';
          } else if (o.units) {
            Json h = {{"topic", o.topic}, {"type", s.type_name()}, {"units", Json::object()}};
            if (dec && ok) {
              for (const auto& v : values) {
                if (!fieldSelected(o.fields, v.path) || !v.unit || v.unit->empty()) continue;
                h["units"][v.path] = *v.unit;
              }
            }
            *out << dump(Json{{"_header", h}}) << '\n';
          }
        }
        const std::string writer = telemetry::guidToString(s.writer_guid());
        if (csv) {
          *out << seconds(t) << ',' << s.reception_ns() << ',' << s.source_ns() << ',' << writer
               << ',' << s.sequence();
          if (dec) {
            row.assign(columns.size(), std::string());
            if (ok) {
              for (const auto& v : values) {
                auto it = column_index.find(v.column);
                if (it == column_index.end()) continue;
                std::string& cell = row[it->second];
                if (v.column.size() != v.path.size() && !cell.empty())
                  cell += ' ';  // sequence element
                cell += v.value.text();
              }
            }
            for (const auto& c : row) *out << ',' << csvCell(c);
          } else {
            *out << ',' << hex(s.payload());
          }
          *out << '\n';
        } else {
          Json line = {{"time_s", t},
                       {"reception_ns", s.reception_ns()},
                       {"source_ns", s.source_ns()},
                       {"writer", writer},
                       {"sequence", s.sequence()}};
          if (dec && ok) {
            for (const auto& v : values) {
              if (fieldSelected(o.fields, v.path)) line[v.path] = jsonValue(v.value);
            }
          } else if (!dec) {
            line["payload_hex"] = hex(s.payload());
          } else {
            line["decode_error"] = true;
          }
          *out << dump(line) << '\n';
        }
        ++written;
        return true;
      },
      [&](std::uint64_t done) {
        const auto now = std::chrono::steady_clock::now();
        if (!o.progress || now - start < std::chrono::seconds(1) ||
            now - last_progress < std::chrono::seconds(1))
          return;
        last_progress = now;
        progress_shown = true;
        fmt::print(stderr, "{}export: {:>5.1f} % read, {} samples written{}", tty ? "\r" : "",
                   rec.totalBytes() ? 100.0 * done / rec.totalBytes() : 100.0, written,
                   tty ? "" : "\n");
      });
  out->flush();
  if (progress_shown) fmt::print(stderr, "{}export: done, {} samples\n", tty ? "\n" : "", written);
  for (const auto& is : rec.issues()) fmt::print(stderr, "hexapod-log: {}\n", is.describe());
  if (decode_errors) {
    fmt::print(stderr, "hexapod-log export: {} samples did not decode (first: {})\n", decode_errors,
               first_decode_error);
  }
  if (!have_type) {
    fmt::print(stderr, "hexapod-log export: {}\n", noTopic(rec, o.topic));
    return 1;
  }
  return 0;
}

}  // namespace hexapod::log
