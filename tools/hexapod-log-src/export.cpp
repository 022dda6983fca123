// hexapod-log export: one topic to CSV or JSON lines with decoded fields.
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <unistd.h>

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

std::string jsonValue(const telemetry::Value& v) {
  using K = telemetry::Value::Kind;
  switch (v.kind) {
    case K::String:
    case K::Enum: return telemetry::jsonQuote(v.s);
    case K::Float32:
    case K::Float64: return std::isfinite(v.d) ? v.text() : "null";
    default: return v.text();
  }
}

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

int exportTopic(const Options& o) {
  if (o.topic.empty()) {
    std::fprintf(stderr, "hexapod-log export: --topic is required\n");
    return 2;
  }
  if (o.format != "csv" && o.format != "jsonl") {
    std::fprintf(stderr, "hexapod-log export: --format must be csv or jsonl\n");
    return 2;
  }
  Recording rec(o.path);
  std::ofstream file;
  std::ostream* out = &std::cout;
  if (!o.output.empty() && o.output != "-") {
    file.open(o.output);
    if (!file) {
      std::fprintf(stderr, "hexapod-log export: cannot write %s\n", o.output.c_str());
      return 1;
    }
    out = &file;
  }
  const bool csv = o.format == "csv";
  const telemetry::CdrDecoder* dec = nullptr;
  bool have_type = false, header_done = false;
  std::vector<std::string> columns;     // decoded field columns (CSV)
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
      o.range, [&](const std::string& topic) { return topic == o.topic; },
      [&](const pb::Sample& s, double t) {
        if (!have_type) {
          have_type = true;
          dec = rec.decoder(s.type_name());
          if (!dec) {
            std::fprintf(stderr, "hexapod-log export: %s: %s; exporting raw payloads (hex)\n", o.topic.c_str(),
                         rec.why(s.type_name()).c_str());
          }
        }
        bool ok = true;
        if (dec) {
          try {
            dec->decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()), s.payload().size(), values);
          } catch (const std::exception& e) {
            ok = false;
            if (!decode_errors++) first_decode_error = e.what();
          }
        }
        if (!header_done) {
          header_done = true;
          if (csv) {
            std::string h = "time_s,reception_ns,source_ns,writer,sequence";
            if (dec) {
              // Columns from the IDL: fixed arrays expanded, a sequence in one cell (values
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
            std::string h = "{\"_header\":{\"topic\":" + telemetry::jsonQuote(o.topic) +
                            ",\"type\":" + telemetry::jsonQuote(s.type_name()) + ",\"units\":{";
            bool first = true;
            if (dec && ok) {
              for (const auto& v : values) {
                if (!fieldSelected(o.fields, v.path) || !v.unit || v.unit->empty()) continue;
                h += (first ? "" : ",") + telemetry::jsonQuote(v.path) + ":" + telemetry::jsonQuote(*v.unit);
                first = false;
              }
            }
            *out << h << "}}}\n";
          }
        }
        const std::string writer = telemetry::guidToString(s.writer_guid());
        if (csv) {
          *out << seconds(t) << ',' << s.reception_ns() << ',' << s.source_ns() << ',' << writer << ','
               << s.sequence();
          if (dec) {
            row.assign(columns.size(), std::string());
            if (ok) {
              for (const auto& v : values) {
                auto it = column_index.find(v.column);
                if (it == column_index.end()) continue;
                std::string& cell = row[it->second];
                if (v.column.size() != v.path.size() && !cell.empty()) cell += ' ';  // sequence element
                cell += v.value.text();
              }
            }
            for (const auto& c : row) *out << ',' << csvCell(c);
          } else {
            *out << ',' << hex(s.payload());
          }
          *out << '\n';
        } else {
          *out << "{\"time_s\":" << seconds(t) << ",\"reception_ns\":" << s.reception_ns()
               << ",\"source_ns\":" << s.source_ns() << ",\"writer\":\"" << writer
               << "\",\"sequence\":" << s.sequence();
          if (dec && ok) {
            for (const auto& v : values) {
              if (fieldSelected(o.fields, v.path)) *out << ',' << telemetry::jsonQuote(v.path) << ':' << jsonValue(v.value);
            }
          } else if (!dec) {
            *out << ",\"payload_hex\":\"" << hex(s.payload()) << '"';
          } else {
            *out << ",\"decode_error\":true";
          }
          *out << "}\n";
        }
        ++written;
        return true;
      },
      [&](std::uint64_t done) {
        const auto now = std::chrono::steady_clock::now();
        if (!o.progress || now - start < std::chrono::seconds(1) || now - last_progress < std::chrono::seconds(1)) return;
        last_progress = now;
        progress_shown = true;
        std::fprintf(stderr, "%sexport: %5.1f %% read, %llu samples written%s", tty ? "\r" : "",
                     rec.totalBytes() ? 100.0 * done / rec.totalBytes() : 100.0, (unsigned long long)written,
                     tty ? "" : "\n");
      });
  out->flush();
  if (progress_shown) std::fprintf(stderr, "%sexport: done, %llu samples\n", tty ? "\n" : "", (unsigned long long)written);
  for (const auto& is : rec.issues()) std::fprintf(stderr, "hexapod-log: %s\n", is.describe().c_str());
  if (decode_errors) {
    std::fprintf(stderr, "hexapod-log export: %llu samples did not decode (first: %s)\n",
                 (unsigned long long)decode_errors, first_decode_error.c_str());
  }
  if (!have_type) {
    std::fprintf(stderr, "hexapod-log export: no samples of topic '%s' in %s\n", o.topic.c_str(), o.path.c_str());
    return 1;
  }
  return 0;
}

}  // namespace hexapod::log
