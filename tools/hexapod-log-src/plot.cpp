// hexapod-log plot: chosen fields of one topic against time, one panel per field, to PNG or SVG,
// with gnuplot (Debian gnuplot-nox) or matplotlib (/usr/bin/python3, Debian python3-matplotlib).
// The x axis is the sample's own time (plot_time.cpp), the y axes carry names and units.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "plot_time.hpp"

namespace hexapod::log {

namespace {

int runCommand(const std::vector<std::string>& argv) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> a;
    a.reserve(argv.size() + 1);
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

// argv: data.tsv out title xlabel; the TSV's header names the panels' y labels.
const char* kMatplotlib = R"(import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
data, out, title, xlabel = sys.argv[1:5]
with open(data) as f:
    names = f.readline().rstrip("\n").split("\t")
    cols = [[] for _ in names]
    for line in f:
        for i, v in enumerate(line.rstrip("\n").split("\t")):
            cols[i].append(float(v) if v else float("nan"))
n = len(names) - 1
fig, axes = plt.subplots(n, 1, sharex=True, squeeze=False, figsize=(12, 1.2 + 1.9 * n))
for i in range(n):
    ax = axes[i][0]
    ax.plot(cols[0], cols[i + 1], linewidth=0.8)
    ax.set_ylabel(names[i + 1], fontsize="small")
    ax.grid(True)
axes[-1][0].set_xlabel(xlabel)
fig.suptitle(title)
fig.align_ylabels()
fig.tight_layout()
fig.savefig(out)
)";

std::string defaultOutput(const std::string& topic) {
  std::string name = "hexapod-log-";
  for (char c : topic) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name + ".png";
}

constexpr std::size_t kMaxPanels = 24;

}  // namespace

int plot(const Options& given) {
  Options o = given;
  if (o.topic.empty() || o.fields.empty()) {
    fmt::print(stderr, "hexapod-log plot: --topic and --fields are required\n");
    return 2;
  }
  const std::string output = o.output.empty() ? defaultOutput(o.topic) : o.output;
  const std::string ext = std::filesystem::path(output).extension().string();
  if (ext != ".png" && ext != ".svg") {
    fmt::print(stderr, "hexapod-log plot: --output must end in .png or .svg\n");
    return 2;
  }
  const UnitChoice units = parseUnits(o.plot_units);  // throws UsageError
  const TimeBase base = parseTimeBase(o.time);        // throws UsageError
  Recording rec(o.path);
  const auto& dec = topicDecoder(rec, o.topic);
  o.fields = checkFields(dec, o.topic, o.fields);
  SampleClock clock(rec, dec, base);

  std::vector<std::string> columns;  // field paths, in the type's order
  std::vector<std::string> si_units;
  std::map<std::string, std::size_t> index;
  std::vector<double> times;
  std::vector<std::vector<double>> series;
  std::vector<telemetry::FieldValue> values;
  std::uint64_t undecodable = 0, untimed = 0;
  rec.forEachSample(
      o.range, [&](const std::string& topic) { return topic == o.topic; },
      [&](const pb::Sample& s, double) {
        try {
          dec.decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()), s.payload().size(),
                     values);
        } catch (const std::exception&) {
          ++undecodable;
          return true;
        }
        if (columns.empty()) {
          for (const auto& v : values) {
            if (!fieldSelected(o.fields, v.path) || !v.value.isNumeric()) continue;
            index[v.path] = columns.size();
            columns.push_back(v.path);
            si_units.push_back(v.unit ? *v.unit : std::string());
          }
          if (columns.empty())
            throw std::runtime_error("no numeric field of " + dec.typeName() +
                                     " matches --fields (see hexapod-log fields)");
          if (columns.size() > kMaxPanels)
            throw std::runtime_error(
                fmt::format("--fields selects {} fields; one panel each, at most {}: select fewer",
                            columns.size(), kMaxPanels));
          series.resize(columns.size());
        }
        const double t = clock.seconds(s, values);
        if (std::isnan(t)) {
          ++untimed;
          return true;
        }
        times.push_back(t);
        for (auto& col : series) col.push_back(NAN);
        for (const auto& v : values) {
          auto it = index.find(v.path);
          if (it != index.end()) series[it->second].back() = v.value.asDouble();
        }
        return true;
      });
  if (times.empty()) {
    fmt::print(stderr, "hexapod-log plot: {}\n",
               untimed ? fmt::format("no sample of {} has a {} ({})", o.topic,
                                     timeBaseName(clock.base()), clock.why())
                       : noTopic(rec, o.topic));
    return 1;
  }
  if (undecodable)
    fmt::print(stderr, "hexapod-log plot: {} samples did not decode (left out)\n", undecodable);
  if (untimed)
    fmt::print(stderr, "hexapod-log plot: {} samples without a {} left out\n", untimed,
               timeBaseName(clock.base()));

  // One panel per field: its display unit from --unit or from the span of its values.
  std::vector<std::string> labels;
  std::vector<double> scale;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const DisplayUnit u = displayUnit(si_units[c], series[c], units);
    labels.push_back(u.name.empty() ? plotName(columns[c])
                                    : fmt::format("{} [{}]", plotName(columns[c]), u.name));
    scale.push_back(u.factor);
  }
  const double first = times.front();
  const std::string data = (std::filesystem::temp_directory_path() /
                            ("hexapod-log-plot-" + std::to_string(::getpid()) + ".tsv"))
                               .string();
  {
    std::ofstream out(data);
    out << "time_s";
    for (const auto& l : labels) out << '\t' << l;
    out << '\n';
    for (std::size_t i = 0; i < times.size(); ++i) {
      out << fmt::format("{:.9f}", times[i] - first);
      for (std::size_t c = 0; c < series.size(); ++c) {
        out << '\t';
        if (!std::isnan(series[c][i])) out << fmt::format("{:.17g}", series[c][i] * scale[c]);
      }
      out << '\n';
    }
  }
  const std::string title =
      o.title.empty() ? fmt::format("{} ({})", o.topic, dec.typeName()) : o.title;
  const std::string xlabel =
      fmt::format("time since the first sample [s] ({})", timeBaseName(clock.base()));
  int rc;
  if (o.plotter == "matplotlib") {
    rc = runCommand({"/usr/bin/python3", "-c", kMatplotlib, data, output, title, xlabel});
  } else {
    const int height = static_cast<int>(120 + 190 * labels.size());
    std::string script =
        ext == ".png" ? fmt::format("set terminal pngcairo size 1200,{} noenhanced\n", height)
                      : fmt::format("set terminal svg size 1200,{} dynamic noenhanced\n", height);
    script += "set output " + gpQuote(output) + "\nset datafile separator \"\\t\"\n" +
              "set datafile missing \"\"\nset grid\nunset key\nset lmargin 16\nset rmargin 4\n" +
              // Ticks as plain numbers to 10 digits: a 1 m base z moving by micrometres keeps
              // distinct labels (gnuplot's default %g would print 1000 for all of them).
              "set format y \"%.10g\"\nset multiplot layout " + std::to_string(labels.size()) +
              ",1 title " + gpQuote(title) + "\n";
    for (std::size_t i = 0; i < labels.size(); ++i) {
      script += "set ylabel " + gpQuote(labels[i]) + "\n";
      script += i + 1 == labels.size() ? "set xlabel " + gpQuote(xlabel) + "\n" : "unset xlabel\n";
      script += "plot " + gpQuote(data) + " using 1:" + std::to_string(i + 2) +
                " skip 1 with lines lw 1.2\n";
    }
    script += "unset multiplot\n";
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
  fmt::print("{}\n", std::filesystem::absolute(output).string());
  fmt::print(stderr, "hexapod-log plot: {} samples, {} panels, x: {}\n", times.size(),
             labels.size(), timeBaseName(clock.base()));
  return 0;
}

}  // namespace hexapod::log
