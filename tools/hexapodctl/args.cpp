#include "args.hpp"

#include <fmt/format.h>

#include <climits>
#include <cmath>
#include <iterator>

namespace hexapod::ctl {

namespace {

using cli::Dimension;

constexpr std::size_t kMaxSender = 32;  // HexapodCommand.sender is string<32>

struct VerbInfo {
  const char* name;
  Verb verb;
  const char* description;
};

constexpr VerbInfo kVerbs[] = {
    {"status", Verb::Status, "Print the current status (the durable HexapodStatus) and exit"},
    {"enable", Verb::Enable, "Close the loop at the estimated pose and hold it"},
    {"disable", Verb::Disable, "Safe state (hold / brake); while moving, a controlled stop first"},
    {"move", Verb::Move,
     "Straight-line move in the user frame, e.g. move x=10mm rz=0.1deg (absolute: axes not "
     "given are 0)"},
    {"home", Verb::Home, "Move to the user-frame origin"},
    {"pivot", Verb::Pivot, "Set the pivot point (platform frame), e.g. pivot 0 0 500mm"},
    {"limits", Verb::Limits,
     "Set motion and workspace limits, e.g. limits vel=5mm/s wrot=2deg (keys not given keep "
     "their value)"},
    {"track", Verb::Track, "Follow a CSV file of time-tagged poses (CMD_TRACK, then the samples)"},
    {"stop", Verb::Stop, "Controlled, jerk-limited stop, then hold"},
    {"abort", Verb::Abort, "Immediate safe state (hold / brake)"},
    {"clear", Verb::Clear, "Clear a fault (CLEAR_FAULT, to DISABLED)"},
    {"fault", Verb::Fault,
     "Simulation only: inject a fault into hexapod_sim (hexapod/sim/Fault), e.g. fault sensor "
     "jump 3 5um, fault actuator partial 2 50%, fault clear 3"},
    {"telescope", Verb::Telescope,
     "A TCS simulator: telescope play FILE publishes hexapod/TelescopeState from a CSV of "
     "keyframes (elevation, temperatures, exposing; docs/telescope.md)"},
    {"compensation", Verb::Compensation,
     "Switch the planner's look-up compensation on or off (takes effect, as a smooth blend, "
     "at the next demand; never moves a holding hexapod)"},
};

constexpr const char* kDescription =
    "Commands the hexapod over DDS (the TCS interface: hexapod/HexapodCommand, CommandAck, "
    "HexapodStatus, HexapodEvent, TrackTarget) and waits for the final acknowledgement, showing "
    "the planned duration and distance and the progress of a motion.";

constexpr const char* kFooter =
    R"(Units are required on every non-zero value: lengths m, mm, um, nm; angles rad, mrad,
urad, deg, arcmin, arcsec; rates /s, /s^2, /s^3; times s, ms, us, min, h. x=10 is refused.
The domain comes from --domain or $HEXAPOD_DOMAIN.

exit codes:
  0    completed (with --no-wait: accepted)
  1    rejected (the reason is printed)
  2    usage error (arguments, track or telescope file)
  3    timed out (no planner on the domain, no acknowledgement, no status)
  4    DDS / QoS profile setup error; fault: nobody reads hexapod/sim/Fault
  5    failed (stopped, aborted, fault)
  130  interrupted (Ctrl-C while waiting: the command goes on; hexapodctl stop stops a move))";

// Splits "key=value"; throws when there is no '='.
std::pair<std::string, std::string> keyValue(const std::string& tok, const char* what) {
  const auto eq = tok.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError("'" + tok + "': expected " + what);
  return {tok.substr(0, eq), tok.substr(eq + 1)};
}

void parseMove(const std::vector<std::string>& pos, Options& o) {
  static const char* axes[] = {"x", "y", "z", "rx", "ry", "rz"};
  bool seen[6] = {};
  for (const auto& tok : pos) {
    const auto [k, v] =
        keyValue(tok, "an axis value like x=10mm or rx=0.1deg (axes x y z rx ry rz)");
    int i = 0;
    while (i < 6 && k != axes[i]) ++i;
    if (i == 6)
      throw UsageError(fmt::format("'{}': unknown axis '{}' (axes: x y z rx ry rz)", tok, k));
    if (seen[i]) throw UsageError(fmt::format("'{}': axis {} given twice", tok, k));
    seen[i] = true;
    if (i < 3)
      o.translation[i] = cli::parseQuantity(v, Dimension::Length, 0, tok);
    else
      o.rotation[i - 3] = cli::parseQuantity(v, Dimension::Angle, 0, tok);
  }
  if (pos.empty())
    throw UsageError(
        "move: give at least one axis, e.g. move x=10mm rz=0.1deg (use 'home' for the origin)");
}

void parseLimits(const std::vector<std::string>& pos, Options& o) {
  struct Key {
    const char* name;
    Dimension dim;
    int per_s;
    double* out;
  };
  auto& l = o.limits;
  const Key keys[] = {
      {"vel", Dimension::Length, 1, &l.velocity},
      {"acc", Dimension::Length, 2, &l.acceleration},
      {"jerk", Dimension::Length, 3, &l.jerk},
      {"rvel", Dimension::Angle, 1, &l.rot_velocity},
      {"racc", Dimension::Angle, 2, &l.rot_acceleration},
      {"rjerk", Dimension::Angle, 3, &l.rot_jerk},
      {"wx", Dimension::Length, 0, &l.workspace[0]},
      {"wy", Dimension::Length, 0, &l.workspace[1]},
      {"wz", Dimension::Length, 0, &l.workspace[2]},
      {"wrot", Dimension::Angle, 0, &l.workspace_rotation},
  };
  if (pos.empty())
    throw UsageError(
        "limits: give at least one of vel= acc= jerk= rvel= racc= rjerk= wx= wy= wz= wrot=");
  for (const auto& tok : pos) {
    const auto [k, v] = keyValue(tok, "a limit like vel=5mm/s or wrot=2deg");
    const Key* key = nullptr;
    for (const auto& c : keys)
      if (k == c.name) key = &c;
    if (!key)
      throw UsageError(fmt::format(
          "'{}': unknown limit '{}' (vel acc jerk rvel racc rjerk wx wy wz wrot)", tok, k));
    const double x = cli::parseQuantity(v, key->dim, key->per_s, tok);
    if (x < 0)
      throw UsageError("'" + tok + "': a limit cannot be negative (0 keeps the active value)");
    *key->out = x;
  }
}

}  // namespace

const char* toString(Verb v) {
  for (const auto& info : kVerbs)
    if (info.verb == v) return info.name;
  return "?";
}

std::optional<int> parseArgs(const std::vector<std::string>& args, const char* env_domain,
                             Options& o, cli::Streams s) {
  o = Options{};
  CLI::App app(kDescription, "hexapodctl");
  cli::applyConventions(app);
  app.footer(kFooter);
  // At most one command; none is reported below (CLI11's "subcommand required" would hide a
  // mistyped command that is close to none: `hexapodctl jump` must name 'jump').
  app.require_subcommand(0, 1);
  cli::addDomain(app, o.domain, "DDS domain id, 0-232 (default $HEXAPOD_DOMAIN)");
  app.add_option("--profile", o.profile,
                 "Fast DDS XML profiles (default deploy/qos/single_host.xml of this build)")
      ->type_name("FILE");
  app.add_option("--security", o.security,
                 "DDS-Security: directory of the identity files (tools/hexapod-pki layout; "
                 "default $HEXAPOD_SECURITY, else plain DDS)")
      ->type_name("DIR");
  app.add_option("--identity", o.identity,
                 "DDS-Security: the identity in that directory, tcs or operator (the ones "
                 "allowed to command; default operator), injector for `fault` (the only one "
                 "allowed to write simulated faults; its default there)")
      ->type_name("NAME");
  CLI::Option* timeout = cli::addQuantity(
      app, "--timeout", o.timeout_s, Dimension::Time,
      "Wait this long for the final acknowledgement (status: for the first sample, default 5s)",
      {0, 1e-3, 7 * 86400.0, "s"});
  app.add_option("--sender", o.sender,
                 "Sender identity, 1-32 characters (default hexapodctl@host:pid)")
      ->type_name("NAME")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return v.empty() || v.size() > kMaxSender
                       ? "'" + v + "' has " + std::to_string(v.size()) +
                             " characters; a sender has 1..32"
                       : std::string();
          },
          "", "sender"));
  double valid_for = 0;
  CLI::Option* valid_for_opt = cli::addQuantity(
      app, "--valid-for", valid_for, Dimension::Time,
      "The command expires this long after it is sent (planner: REJECTED too late)",
      {0, 0, 86400.0, "s"});
  valid_for_opt->default_str("");
  app.add_flag("--no-wait", o.no_wait,
               "Return after the first acknowledgement (ACCEPTED) instead of the final one");
  app.fallthrough();  // global options after the subcommand, as in `enable --timeout 10s`

  std::vector<std::string> pos;
  int count = 0;
  std::string telescope_clock = "wall";
  for (const auto& info : kVerbs) {
    CLI::App* sub = app.add_subcommand(info.name, info.description);
    sub->fallthrough();
    switch (info.verb) {
      case Verb::Status:
        sub->add_flag("--watch", o.watch,
                      "One line per status sample (and the events) until Ctrl-C");
        sub->add_flag("--json", o.json, "One JSON object per sample, SI units");
        sub->add_option("--count", count, "With --watch: stop after N samples (N >= 1)")
            ->check(CLI::Range(1, INT_MAX))
            ->type_name("N");  // after check(): Range would append its bounds to the name
        break;
      case Verb::Move:
        sub->add_flag("--relative", o.relative, "Offset from the current target instead");
        sub->add_option("axes", pos,
                        "AXIS=VALUE: x y z (m, mm, um, nm) and rx ry rz (rad, mrad, urad, deg, "
                        "arcmin, arcsec; fixed base axes, R = Rz Ry Rx)")
            ->type_name("AXIS=VALUE");
        break;
      case Verb::Limits:
        sub->add_option("limits", pos,
                        "KEY=VALUE: vel= acc= jerk= (mm/s, mm/s^2, mm/s^3, ...), rvel= racc= "
                        "rjerk= (deg/s, ...), wx= wy= wz= (workspace half range), wrot= (angle); "
                        "0 keeps the active value")
            ->type_name("KEY=VALUE");
        break;
      case Verb::Pivot:
        sub->add_option("xyz", pos, "X Y Z: three lengths, platform frame")->type_name("LENGTH");
        break;
      case Verb::Fault:
        // Every word positional, negative values included ("jump 3 -5um"): CLI11 would read
        // "-5um" as an option otherwise.
        sub->prefix_command();
        sub->add_option("words", pos, std::string("WHAT CH [VALUE]: ") + faultUsage())
            ->type_name("WORD");
        break;
      case Verb::Track:
        sub->add_option("file", o.track_file,
                        "CSV: header t_s (or t_ms, ...) and any of x_m y_m z_m (or _mm, _um, _nm), "
                        "rx_rad ry_rad rz_rad (or _mrad, _urad, _deg, _arcmin, _arcsec); times "
                        "from the start of the stream")
            ->type_name("FILE")
            ->required();
        cli::addQuantity(*sub, "--lead", o.lead_s, Dimension::Time,
                         "Send each sample this long before its time", {0, 0, 10, "s"});
        break;
      case Verb::Telescope: {
        sub->require_subcommand(1, 1);
        CLI::App* play = sub->add_subcommand(
            "play", "Play a telescope file as hexapod/TelescopeState at --rate, interpolating");
        play->fallthrough();
        play->add_option("file", o.telescope_file,
                         "CSV: header t_s (or _min, ...), el_deg (or _rad, ...), and any of "
                         "az_deg, structure_K (or _degC), ambient_K, exposing (0/1)")
            ->type_name("FILE")
            ->required();
        cli::addQuantity(*play, "--rate", o.telescope_rate_hz, Dimension::Frequency,
                         "TelescopeState samples per second", {0, 1, 100, "Hz"});
        play->add_flag("--hold", o.telescope_hold,
                       "After the last keyframe go on publishing it until Ctrl-C (default: exit)");
        play->add_option("--clock", telescope_clock,
                         "wall: keyframe times on this computer's clock from the start; sim: on "
                         "the simulator's clock (hexapod/sim/SensorReadings), for lockstep runs")
            ->check(CLI::IsMember({"wall", "sim"}))
            ->capture_default_str()
            ->type_name("wall|sim");
        break;
      }
      case Verb::Compensation:
        sub->add_option("state", pos, "on or off")->type_name("on|off");
        break;
      default:
        break;
    }
  }
  if (const auto rc = cli::parse(app, args, s)) return rc;

  if (app.get_subcommands().empty()) {
    std::string names;
    for (const auto& info : kVerbs) names += std::string(names.empty() ? "" : ", ") + info.name;
    s.err << "hexapodctl: no command given (commands: " << names << ")\n"
          << "Run 'hexapodctl --help' for the options.\n";
    return kExitUsage;
  }
  const CLI::App* chosen = app.get_subcommands().front();
  for (const auto& info : kVerbs)
    if (chosen->get_name() == info.name) o.verb = info.verb;
  try {
    if (valid_for_opt->count() > 0) {
      if (o.verb == Verb::Status) throw UsageError("--valid-for does not apply to 'status'");
      o.valid_for_s = valid_for;
    }
    if (o.no_wait && o.verb == Verb::Status)
      throw UsageError("--no-wait does not apply to 'status'");
    if (count > 0) {
      if (!o.watch) throw UsageError("--count needs --watch");
      o.count = count;
    }
    o.telescope_sim_clock = telescope_clock == "sim";
    switch (o.verb) {
      case Verb::Move:
        parseMove(pos, o);
        break;
      case Verb::Limits:
        parseLimits(pos, o);
        break;
      case Verb::Fault:
        o.fault = parseFault(pos);
        break;
      case Verb::Compensation:
        if (pos.size() != 1 || (pos[0] != "on" && pos[0] != "off"))
          throw UsageError("compensation: expected on or off, e.g. hexapodctl compensation on");
        o.compensation_on = pos[0] == "on";
        break;
      case Verb::Pivot:
        if (pos.size() != 3)
          throw UsageError(
              "pivot: expected X Y Z with units (platform frame), e.g. pivot 0 0 500mm");
        for (std::size_t k = 0; k < 3; ++k)
          o.pivot[k] = cli::parseQuantity(pos[k], Dimension::Length, 0, pos[k]);
        break;
      default:
        break;
    }
    if (o.domain < 0) {
      if (!env_domain)
        throw UsageError(
            "no DDS domain: give --domain N or set HEXAPOD_DOMAIN (hexapod-run prints its "
            "domain)");
      double d = 0;
      if (!cli::parseNumber(env_domain, d) || d != std::floor(d) || d < 0 || d > 232)
        throw UsageError(std::string("HEXAPOD_DOMAIN='") + env_domain + "': expected 0..232");
      o.domain = static_cast<int>(d);
    }
  } catch (const std::exception& e) {  // UsageError, cli::QuantityError
    s.err << "hexapodctl: " << e.what() << "\n"
          << "Run 'hexapodctl " << chosen->get_name() << " --help' for the options.\n";
    return kExitUsage;
  }
  // Both answer at once or not at all: a minute's wait would only hide a missing process.
  if ((o.verb == Verb::Status || o.verb == Verb::Fault) && timeout->count() == 0) o.timeout_s = 5;
  return std::nullopt;
}

std::string defaultSender(const std::string& host, long pid) {
  const std::string head = "hexapodctl@", tail = ":" + std::to_string(pid);
  const std::size_t room =
      kMaxSender > head.size() + tail.size() ? kMaxSender - head.size() - tail.size() : 0;
  return head + host.substr(0, room) + tail;
}

}  // namespace hexapod::ctl
