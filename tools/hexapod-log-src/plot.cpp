// hexapod-log plot: chosen fields of one topic against time, to PNG or SVG, with gnuplot
// (Debian gnuplot-nox) or matplotlib (/usr/bin/python3, Debian python3-matplotlib).
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "commands.hpp"

namespace hexapod::log {

namespace {

int runCommand(const std::vector<std::string>& argv) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execvp(a[0], a.data());
    fmt::print(stderr, "hexapod-log plot: cannot run {}\n", a[0]);
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

std::string gpQuote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

const char* kMatplotlib = R"(import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
data, out, title = sys.argv[1], sys.argv[2], sys.argv[3]
with open(data) as f:
    names = f.readline().rstrip("\n").split("\t")
    cols = [[] for _ in names]
    for line in f:
        for i, v in enumerate(line.rstrip("\n").split("\t")):
            cols[i].append(float(v) if v else float("nan"))
fig, ax = plt.subplots(figsize=(12, 6))
for i in range(1, len(names)):
    ax.plot(cols[0], cols[i], label=names[i], linewidth=0.8)
ax.set_xlabel("time [s]")
ax.set_title(title)
ax.grid(True)
ax.legend(loc="best", fontsize="small")
fig.tight_layout()
fig.savefig(out)
)";

}  // namespace

int plot(const Options& o) {
  if (o.topic.empty() || o.fields.empty() || o.output.empty()) {
    fmt::print(stderr,
               "hexapod-log plot: --topic, --fields and --output (.png or .svg) are required\n");
    return 2;
  }
  const std::string ext = std::filesystem::path(o.output).extension().string();
  if (ext != ".png" && ext != ".svg") {
    fmt::print(stderr, "hexapod-log plot: --output must end in .png or .svg\n");
    return 2;
  }
  Recording rec(o.path);
  const std::string data = (std::filesystem::temp_directory_path() /
                            ("hexapod-log-plot-" + std::to_string(::getpid()) + ".tsv"))
                               .string();
  std::ofstream out(data);
  std::vector<std::string> columns, labels;
  std::map<std::string, std::size_t> index;
  std::vector<telemetry::FieldValue> values;
  std::vector<std::string> row;
  const telemetry::TypeDecoder* dec = nullptr;
  bool have_type = false;
  std::uint64_t n = 0;
  std::string problem;
  rec.forEachSample(
      o.range, [&](const std::string& topic) { return topic == o.topic; },
      [&](const pb::Sample& s, double t) {
        if (!have_type) {
          have_type = true;
          dec = rec.decoder(s.type_name());
          if (!dec) {
            problem = rec.why(s.type_name());
            return false;
          }
        }
        try {
          dec->decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()), s.payload().size(),
                      values);
        } catch (const std::exception&) {
          return true;
        }
        if (columns.empty()) {
          for (const auto& v : values) {
            if (!fieldSelected(o.fields, v.path) || !v.value.isNumeric()) continue;
            index[v.path] = columns.size();
            columns.push_back(v.path);
            labels.push_back(v.unit && !v.unit->empty() ? v.path + " (" + *v.unit + ")" : v.path);
          }
          if (columns.empty()) {
            problem = "no numeric field of " + s.type_name() + " matches --fields";
            return false;
          }
          out << "time_s";
          for (const auto& l : labels) out << '\t' << l;
          out << '\n';
        }
        row.assign(columns.size(), std::string());
        for (const auto& v : values) {
          auto it = index.find(v.path);
          if (it != index.end()) {
            row[it->second] = fmt::format("{:.17g}", v.value.asDouble());
          }
        }
        out << fmt::format("{:.9f}", t);
        for (const auto& c : row) out << '\t' << c;
        out << '\n';
        ++n;
        return true;
      });
  out.close();
  if (!problem.empty() || n == 0) {
    fmt::print(stderr, "hexapod-log plot: {}\n",
               !problem.empty() ? problem : "no samples of " + o.topic + " in range");
    std::filesystem::remove(data);
    return 1;
  }
  const std::string title = o.title.empty() ? o.topic : o.title;
  int rc;
  if (o.plotter == "matplotlib") {
    rc = runCommand({"/usr/bin/python3", "-c", kMatplotlib, data, o.output, title});
  } else {
    std::string script = ext == ".png" ? "set terminal pngcairo size 1200,650 noenhanced\n"
                                       : "set terminal svg size 1200,650 dynamic noenhanced\n";
    script += "set output " + gpQuote(o.output) + "\nset title " + gpQuote(title) +
              "\nset xlabel \"time [s]\"\nset grid\nset key outside right\nset datafile separator "
              "\"\\t\"\n"
              "set datafile missing \"\"\nplot ";
    for (std::size_t i = 0; i < labels.size(); ++i) {
      script += (i ? ", " : "") + gpQuote(data) + " using 1:" + std::to_string(i + 2) +
                " skip 1 with lines title " + gpQuote(labels[i]);
    }
    script += "\n";
    const std::string gp = data + ".gp";
    std::ofstream(gp) << script;
    rc = runCommand({"gnuplot", gp});
    std::filesystem::remove(gp);
  }
  std::filesystem::remove(data);
  if (rc != 0) {
    fmt::print(stderr, "hexapod-log plot: {} failed (exit {})\n", o.plotter, rc);
    return 1;
  }
  fmt::print(stderr, "hexapod-log plot: {} samples, {} series -> {}\n", n, columns.size(),
             o.output);
  return 0;
}

}  // namespace hexapod::log
