// hexapod-design: the design paper's analyses (seed 001) from a geometry file.
//   hexapod-design <geometry.pbtxt> <analysis> [options] [--json | --csv]
// See usage() and docs/design-tools.md.
#include "analyses.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace hexapod;
using namespace hexapod::design_tool;

const char* kUsage = R"(usage: hexapod-design <geometry.pbtxt> <analysis> [options] [--json | --csv]

analyses:
  legs                nominal leg lengths, strokes and joint angles at home
  resolution          leg-length changes for single platform steps (design paper Table 1)
  reverse-resolution  platform resolution from one sensor / actuator resolution step
  joint-angles        joint angles over a move (law of cosines) and from the mounting axes
  loads               actuator forces holding the payload at telescope elevations
  stiffness           6x6 Cartesian stiffness, per-axis stiffness, sag under the payload
  workspace           envelope slices (X-Z at Y=0, X-Y at a Z) with CSV and PNG/SVG plots
  conditioning        sensor/actuator conditioning and pose noise for the configured noise
  all                 everything above (workspace: both slices, files in --out-dir)

options (SI units: m, rad; motions are x,y,z,rx,ry,rz from home, rotations about fixed
base axes through the pivot):
  --steps dx,dy,dz,rx,ry,rz    resolution steps (default 1e-4 m and 0.1 deg = 0.001745 rad)
  --sensor-resolution M        reverse-resolution: sensor step (default 5e-9 m)
  --actuator-resolution M      reverse-resolution: actuator step (default 5e-9 m)
  --from x,y,z,rx,ry,rz        joint-angles: start of the move (default home)
  --to x,y,z,rx,ry,rz          joint-angles: end of the move (default: half the workspace
                               in x, a quarter in y, z and of the max rotation about each axis)
  --at x,y,z,rx,ry,rz          loads, stiffness: pose (default home); reverse-resolution,
                               conditioning: an extra pose
  --elevation RAD              loads: one elevation (default 90, 60, 30, 0 deg)
  --slice xz|xy                workspace: which slice (default xz; 'all' does both)
  --z M                        workspace xy: height offset from home (default 0)
  --rays N                     workspace: rays of the polar grid (default 360)
  --out-dir DIR                workspace: write CSV and plots there ('all': default
                               ./hexapod-design-out)
  --json | --csv               machine output in SI units (default: tables for people)
  -h, --help                   this text

exit status: 0 ok, 1 the geometry or an analysis failed, 2 bad command line
)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parseNumber(const std::string& text, const std::string& what) {
  const char* s = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (text.empty() || end == s || *end != '\0' || !std::isfinite(v)) {
    throw UsageError(what + ": '" + text + "' is not a finite number");
  }
  return v;
}

Vector6d parseMotion(const std::string& text, const std::string& what) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string p;
  while (std::getline(ss, p, ',')) parts.push_back(p);
  if (parts.size() != 6 || (!text.empty() && text.back() == ',')) {
    throw UsageError(what + ": expected 6 comma-separated numbers x,y,z,rx,ry,rz (m, rad), got '" +
                     text + "'");
  }
  Vector6d v;
  for (int i = 0; i < 6; ++i) v(i) = parseNumber(parts[i], what);
  return v;
}

using Analysis = std::vector<Section> (*)(const Context&);

const std::vector<std::pair<std::string, Analysis>>& analyses() {
  static const std::vector<std::pair<std::string, Analysis>> a = {
      {"legs", analyseLegs},
      {"resolution", analyseResolution},
      {"reverse-resolution", analyseReverseResolution},
      {"joint-angles", analyseJointAngles},
      {"loads", analyseLoads},
      {"stiffness", analyseStiffness},
      {"conditioning", analyseConditioning},
      {"workspace", analyseWorkspace},
  };
  return a;
}

// Which options each analysis takes (all takes every one).
const std::map<std::string, std::set<std::string>>& allowedOptions() {
  static const std::map<std::string, std::set<std::string>> m = {
      {"legs", {}},
      {"resolution", {"--steps"}},
      {"reverse-resolution", {"--sensor-resolution", "--actuator-resolution", "--at"}},
      {"joint-angles", {"--from", "--to"}},
      {"loads", {"--elevation", "--at"}},
      {"stiffness", {"--at"}},
      {"conditioning", {"--at"}},
      {"workspace", {"--slice", "--z", "--rays", "--out-dir"}},
  };
  return m;
}

int run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args) {
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    }
  }
  if (args.size() < 2) throw UsageError("need a geometry file and an analysis");
  const std::string file = args[0];
  const std::string analysis = args[1];
  const bool all = analysis == "all";
  if (!all && !allowedOptions().count(analysis))
    throw UsageError("unknown analysis '" + analysis + "'");

  Options options;
  Format format = Format::Text;
  std::set<std::string> given;
  for (std::size_t i = 2; i < args.size(); ++i) {
    std::string name = args[i];
    std::string value;
    bool has_value = false;
    if (const auto eq = name.find('='); name.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    if (name == "--json" || name == "--csv") {
      if (has_value) throw UsageError(name + " takes no value");
      format = name == "--json" ? Format::Json : Format::Csv;
      continue;
    }
    static const std::set<std::string> known = {"--steps",
                                                "--sensor-resolution",
                                                "--actuator-resolution",
                                                "--from",
                                                "--to",
                                                "--at",
                                                "--elevation",
                                                "--slice",
                                                "--z",
                                                "--rays",
                                                "--out-dir"};
    if (!known.count(name)) throw UsageError("unknown option '" + name + "'");
    if (!all && !allowedOptions().at(analysis).count(name)) {
      throw UsageError("option " + name + " does not apply to '" + analysis + "'");
    }
    if (!has_value) {
      if (i + 1 >= args.size()) throw UsageError(name + " needs a value");
      value = args[++i];
    }
    given.insert(name);
    if (name == "--steps") {
      options.steps = parseMotion(value, name);
    } else if (name == "--sensor-resolution" || name == "--actuator-resolution") {
      const double r = parseNumber(value, name);
      if (!(r > 0)) throw UsageError(name + " must be > 0 m");
      (name == "--sensor-resolution" ? options.sensor_resolution : options.actuator_resolution) = r;
    } else if (name == "--from") {
      options.from = parseMotion(value, name);
    } else if (name == "--to") {
      options.to = parseMotion(value, name);
    } else if (name == "--at") {
      options.at = parseMotion(value, name);
    } else if (name == "--elevation") {
      options.elevation = parseNumber(value, name);
    } else if (name == "--slice") {
      if (value != "xz" && value != "xy")
        throw UsageError("--slice must be xz or xy, got '" + value + "'");
      options.slices = {value};
    } else if (name == "--z") {
      options.z = parseNumber(value, name);
    } else if (name == "--rays") {
      const double n = parseNumber(value, name);
      if (n < 4 || n > 100000 || n != std::floor(n))
        throw UsageError("--rays must be an integer in [4, 100000]");
      options.rays = static_cast<int>(n);
    } else if (name == "--out-dir") {
      if (value.empty()) throw UsageError("--out-dir needs a directory");
      options.out_dir = value;
      options.out_dir_is_default = false;
    }
  }
  if (options.slices.empty())
    options.slices = all ? std::vector<std::string>{"xz", "xy"} : std::vector<std::string>{"xz"};
  if (options.out_dir_is_default) options.out_dir = "hexapod-design-out/" + analysis;
  options.full_tables = format != Format::Text;

  Context context{loadGeometry(file), {}, options};
  context.model = toDesignModel(context.geometry);

  Report report;
  report.geometry = file;
  for (const auto& [name, fn] : analyses()) {
    if (all || name == analysis) report.analyses.emplace_back(name, fn(context));
  }
  write(report, format, std::cout);
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "hexapod-design: error: writing the output failed\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "hexapod-design: " << e.what() << "\n(run 'hexapod-design --help' for usage)\n";
    return 2;
  } catch (const hexapod::ConfigError& e) {
    std::cerr << "hexapod-design: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "hexapod-design: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "hexapod-design: error: unknown failure\n";
    return 1;
  }
}
