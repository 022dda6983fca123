#include "command_line.hpp"

#include "hexapod/cli/quantity.hpp"

#include <fmt/format.h>

#include <cmath>

namespace hexapod::design_tool {
namespace {

namespace cli = hexapod::cli;
constexpr double kDeg = M_PI / 180.0;
// A motion beyond these is a unit mistake, not a hexapod move (the workspace search stops at
// 1 m; the pose parametrisation degenerates at 90 deg).
constexpr double kMaxTranslation = 1.0;       // m
constexpr double kMaxRotation = 90.0 * kDeg;  // rad

const char* kPoseUnits = "x,y,z,rx,ry,rz";

Vector6d poseOf(const std::string& text) {
  const std::array<double, 6> p = cli::parsePose(text);
  Vector6d v;
  for (int i = 0; i < 6; ++i) v(i) = p[static_cast<std::size_t>(i)];
  return v;
}

// "" when `text` is a pose within the limits above, else what is wrong and what is accepted.
std::string checkPose(const std::string& text) {
  try {
    const Vector6d v = poseOf(text);
    for (int i = 0; i < 3; ++i) {
      if (std::abs(v(i)) > kMaxTranslation)
        return "'" + text + "': " + design::axisName(i) + " must be within +-1 m (1000mm)";
    }
    for (int i = 3; i < 6; ++i) {
      if (std::abs(v(i)) > kMaxRotation)
        return "'" + text + "': " + design::axisName(i) + " must be within +-90deg";
    }
    return "";
  } catch (const cli::QuantityError& e) {
    return e.what();
  }
}

CLI::Option* addPose(CLI::App& app, const std::string& name, std::string& text,
                     const std::string& description) {
  return app
      .add_option(name, text,
                  description + " (x,y,z in " + cli::unitList(cli::Dimension::Length) +
                      "; rx,ry,rz in " + cli::unitList(cli::Dimension::Angle) +
                      "; 0 needs no unit)")
      ->type_name(kPoseUnits)
      ->check(CLI::Validator(checkPose, "", "pose"));
}

void addFormat(CLI::App& app, Invocation& in) {
  auto* json = app.add_flag("--json", in.json, "machine output in SI units, JSON");
  auto* csv = app.add_flag("--csv", in.csv, "machine output in SI units, CSV");
  json->excludes(csv);
}

// Each analysis' options, bound to the one Invocation (`all` takes every one of them).
void addSteps(CLI::App& a, Invocation& in) {
  addPose(a, "--steps", in.steps,
          "resolution: the single steps, default 0.1mm,0.1mm,0.1mm,0.1deg,0.1deg,0.1deg");
}
void addResolutions(CLI::App& a, Invocation& in) {
  cli::QuantitySpec spec;
  spec.min = 1e-12;
  spec.max = 1e-3;
  spec.unit = "nm";
  cli::addQuantity(a, "--sensor-resolution", in.options.sensor_resolution, cli::Dimension::Length,
                   "reverse-resolution: one sensor resolution step", spec);
  cli::addQuantity(a, "--actuator-resolution", in.options.actuator_resolution,
                   cli::Dimension::Length, "reverse-resolution: one actuator resolution step",
                   spec);
}
void addAt(CLI::App& a, Invocation& in, const std::string& what) {
  addPose(a, "--at", in.at, what + ": the pose as a motion from home, default home");
}
void addMove(CLI::App& a, Invocation& in) {
  addPose(a, "--from", in.from, "joint-angles: start of the move, from home; default home");
  addPose(a, "--to", in.to,
          "joint-angles: end of the move, from home; default half the workspace in x, a "
          "quarter in y, z and of the max rotation about each axis");
}
void addElevation(CLI::App& a, Invocation& in) {
  cli::QuantitySpec spec;
  spec.min = 0;
  spec.max = 90 * kDeg;
  spec.unit = "deg";
  cli::addQuantity(a, "--elevation", in.elevation, cli::Dimension::Angle,
                   "loads: one telescope elevation (90deg = zenith); default 90, 60, 30 and 0 deg",
                   spec);
}
void addWorkspace(CLI::App& a, Invocation& in) {
  a.add_option_function<std::string>(
       "--slice", [&in](const std::string& s) { in.options.slices = {s}; },
       "workspace: which slice, xz (Y = 0) or xy (at --z); default xz, both for 'all'")
      ->check(CLI::IsMember({"xz", "xy"}));
  cli::QuantitySpec z;
  z.min = -kMaxTranslation;
  z.max = kMaxTranslation;
  z.unit = "mm";
  cli::addQuantity(a, "--z", in.z, cli::Dimension::Length,
                   "workspace xy: height of the slice from home", z);
  a.add_option("--rays", in.options.rays, "workspace: rays of the polar grid")
      ->check(CLI::Range(4, 100000))
      ->capture_default_str();
  a.add_option("--out-dir", in.options.out_dir,
               "workspace: folder for the CSV, the gnuplot script and the plots; default "
               "./hexapod-design-out/<analysis>")
      ->type_name("DIR")
      ->check([](const std::string& s) { return s.empty() ? "needs a folder" : ""; });
}

}  // namespace

const std::vector<std::pair<std::string, std::string>>& analysisNames() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"legs", "nominal leg lengths, strokes and joint angles at home"},
      {"resolution", "leg-length changes for single platform steps (design paper Table 1)"},
      {"reverse-resolution", "platform resolution from one sensor / actuator resolution step"},
      {"joint-angles", "joint angles over a move (law of cosines) and from the mounting axes"},
      {"loads", "actuator forces holding the payload at telescope elevations"},
      {"stiffness", "6x6 Cartesian stiffness, per-axis stiffness, sag under the payload"},
      {"conditioning", "sensor/actuator conditioning and pose noise for the configured noise"},
      {"crb", "Cramer-Rao bound of the pose over the workspace: table, CSV and PNG slice"},
      {"workspace", "envelope slices (X-Z at Y=0, X-Y at a Z): CSV, gnuplot script, PNG/SVG plots"},
  };
  return names;
}

void defineCommandLine(CLI::App& app, Invocation& in) {
  app.description(
      "The design paper's analyses (DeWitt, seed 001) on a hexapod geometry file. Quantities "
      "take units (10mm, 30deg); machine output (--json, --csv) is SI. Exit status: 0 ok, 1 the "
      "geometry or an analysis failed, 2 bad command line. See docs/design-tools.md.");
  app.require_subcommand(1);
  auto geometry = [&in](CLI::App& s) {
    s.add_option("geometry", in.geometry, "geometry file (deploy/geometry/*.pbtxt)")
        ->required()
        ->type_name("FILE");
  };
  for (const auto& [name, help] : analysisNames()) {
    CLI::App* s = app.add_subcommand(name, help);
    geometry(*s);
    addFormat(*s, in);
    if (name == "resolution") addSteps(*s, in);
    if (name == "reverse-resolution") {
      addResolutions(*s, in);
      addAt(*s, in, "reverse-resolution: an extra pose");
    }
    if (name == "joint-angles") addMove(*s, in);
    if (name == "loads") {
      addElevation(*s, in);
      addAt(*s, in, "loads");
    }
    if (name == "stiffness") addAt(*s, in, "stiffness");
    if (name == "conditioning") addAt(*s, in, "conditioning: an extra pose");
    if (name == "workspace") addWorkspace(*s, in);
    if (name == "crb")
      s->add_option("--out-dir", in.options.out_dir,
                    "crb: folder for crb_xz.csv and its plot; default ./hexapod-design-out/crb")
          ->type_name("DIR");
  }
  CLI::App* all = app.add_subcommand("all", "every analysis above; both workspace slices");
  geometry(*all);
  addFormat(*all, in);
  addSteps(*all, in);
  addResolutions(*all, in);
  addAt(*all, in, "reverse-resolution, loads, stiffness, conditioning");
  addMove(*all, in);
  addElevation(*all, in);
  addWorkspace(*all, in);
}

std::string usageProblem(const CLI::App& app, const std::vector<std::string>& args) {
  auto command = [&](const std::string& a) -> const CLI::App* {
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
      if (s->get_name() == a) return s;
    return nullptr;
  };
  if (args.size() >= 2 && !args[0].empty() && args[0][0] != '-' && command(args[0]) == nullptr &&
      command(args[1]) != nullptr) {
    return "the analysis comes first, then the geometry file: " + app.get_name() + " " + args[1] +
           " " + args[0] + " [options]";
  }
  const CLI::App* sub = nullptr;
  for (const auto& a : args) {
    if (a == "--") break;
    if (sub == nullptr) {
      sub = command(a);
      continue;
    }
    if (a.rfind("--", 0) != 0) continue;
    const std::string name = a.substr(0, a.find('='));
    if (sub->get_option_no_throw(name) != nullptr) continue;
    std::string owners;
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
      if (s->get_option_no_throw(name) != nullptr)
        owners.append(owners.empty() ? "" : ", ").append(s->get_name());
    if (!owners.empty())
      return fmt::format("{} does not apply to '{}'; it is an option of {}", name, sub->get_name(),
                         owners);
  }
  return "";
}

void finish(const CLI::App& app, Invocation& in) {
  for (const CLI::App* s : app.get_subcommands()) in.analysis = s->get_name();
  const CLI::App& sub = *app.get_subcommand(in.analysis);
  auto given = [&](const char* name) {
    const CLI::Option* o = sub.get_option_no_throw(name);
    return o != nullptr && o->count() > 0;
  };
  if (!in.steps.empty()) in.options.steps = poseOf(in.steps);
  if (!in.from.empty()) in.options.from = poseOf(in.from);
  if (!in.to.empty()) in.options.to = poseOf(in.to);
  if (!in.at.empty()) in.options.at = poseOf(in.at);
  if (given("--elevation")) in.options.elevation = in.elevation;
  in.options.z = in.z;
  const bool all = in.analysis == "all";
  if (in.options.slices.empty())
    in.options.slices = all ? std::vector<std::string>{"xz", "xy"} : std::vector<std::string>{"xz"};
  in.options.out_dir_is_default = !given("--out-dir");
  if (in.options.out_dir_is_default) in.options.out_dir = "hexapod-design-out/" + in.analysis;
  in.format = in.json ? Format::Json : in.csv ? Format::Csv : Format::Text;
  in.options.full_tables = in.format != Format::Text;
}

std::optional<int> parseCommandLine(CLI::App& app, Invocation& in,
                                    const std::vector<std::string>& args, cli::Streams s) {
  cli::applyConventions(app);
  defineCommandLine(app, in);
  if (const std::string problem = usageProblem(app, args); !problem.empty()) {
    std::string help = app.get_name();  // the --help that lists the options meant
    for (const auto& a : args) {
      const auto named = [&a](const CLI::App* sub) { return sub->get_name() == a; };
      if (!app.get_subcommands(named).empty()) {
        help += " " + a;
        break;
      }
    }
    s.err << app.get_name() << ": " << problem << "\nRun '" << help
          << " --help' for the options.\n";
    return cli::kExitUsage;
  }
  if (const auto code = cli::parse(app, args, s)) return code;
  finish(app, in);
  return std::nullopt;
}

}  // namespace hexapod::design_tool
