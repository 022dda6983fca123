#include "args.hpp"

#include <cmath>
#include <map>

namespace hexapod::ctl {

namespace {

constexpr std::size_t kMaxSender = 32;  // HexapodCommand.sender is string<32>

const std::map<std::string, Verb>& verbs() {
  static const std::map<std::string, Verb> m = {
      {"help", Verb::Help},       {"status", Verb::Status}, {"enable", Verb::Enable},
      {"disable", Verb::Disable}, {"move", Verb::Move},     {"home", Verb::Home},
      {"pivot", Verb::Pivot},     {"limits", Verb::Limits}, {"track", Verb::Track},
      {"stop", Verb::Stop},       {"abort", Verb::Abort},   {"clear", Verb::Clear},
  };
  return m;
}

double number(const std::string& opt, const std::string& v) {
  double x = 0;
  if (!parseNumber(v, x)) throw UsageError(opt + " " + v + ": not a finite number");
  return x;
}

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
    if (i == 6) throw UsageError("'" + tok + "': unknown axis '" + k + "' (axes: x y z rx ry rz)");
    if (seen[i]) throw UsageError("'" + tok + "': axis " + k + " given twice");
    seen[i] = true;
    if (i < 3)
      o.translation[i] = parseQuantity(v, Dimension::Length, 0, tok);
    else
      o.rotation[i - 3] = parseQuantity(v, Dimension::Angle, 0, tok);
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
      throw UsageError("'" + tok + "': unknown limit '" + k +
                       "' (vel acc jerk rvel racc rjerk wx wy wz wrot)");
    const double x = parseQuantity(v, key->dim, key->per_s, tok);
    if (x < 0)
      throw UsageError("'" + tok + "': a limit cannot be negative (0 keeps the active value)");
    *key->out = x;
  }
}

}  // namespace

const char* toString(Verb v) {
  for (const auto& [name, verb] : verbs())
    if (verb == v) return name.c_str();
  return "?";
}

Options parseArgs(const std::vector<std::string>& args, const char* env_domain) {
  Options o;
  bool have_verb = false;
  std::vector<std::string> pos;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + ": missing value");
      return args[++i];
    };
    if (a == "-h" || a == "--help") {
      o.verb = Verb::Help;
      return o;
    } else if (a == "--domain") {
      const double d = number(a, value());
      if (d != std::floor(d) || d < 0 || d > 232)
        throw UsageError("--domain " + args[i] + ": expected 0..232");
      o.domain = static_cast<int>(d);
    } else if (a == "--profile") {
      o.profile = value();
    } else if (a == "--timeout") {
      o.timeout_s = number(a, value());
      if (o.timeout_s <= 0) throw UsageError("--timeout " + args[i] + ": must be > 0 (seconds)");
      o.timeout_given = true;
    } else if (a == "--sender") {
      o.sender = value();
      if (o.sender.empty() || o.sender.size() > kMaxSender)
        throw UsageError("--sender '" + o.sender + "': 1..32 characters");
    } else if (a == "--valid-for") {
      o.valid_for_s = number(a, value());
      if (*o.valid_for_s < 0)
        throw UsageError("--valid-for " + args[i] + ": must be >= 0 (seconds)");
    } else if (a == "--lead") {
      o.lead_s = number(a, value());
      if (o.lead_s < 0 || o.lead_s > 10) throw UsageError("--lead " + args[i] + ": 0..10 seconds");
      o.lead_given = true;
    } else if (a == "--count") {
      const double c = number(a, value());
      if (c < 1 || c != std::floor(c))
        throw UsageError("--count " + args[i] + ": a whole number >= 1");
      o.count = static_cast<int>(c);
    } else if (a == "--no-wait") {
      o.no_wait = true;
    } else if (a == "--watch") {
      o.watch = true;
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--relative") {
      o.relative = true;
    } else if (a.size() > 1 && a[0] == '-' && a[1] == '-') {
      throw UsageError("unknown option " + a + " (see hexapodctl --help)");
    } else if (!have_verb) {
      const auto it = verbs().find(a);
      if (it == verbs().end())
        throw UsageError("unknown command '" + a + "' (see hexapodctl --help)");
      o.verb = it->second;
      have_verb = true;
    } else {
      pos.push_back(a);
    }
  }
  if (!have_verb) throw UsageError("no command given (see hexapodctl --help)");
  if (o.verb == Verb::Help) return o;

  auto only = [&](bool flag, const char* name, std::initializer_list<Verb> allowed) {
    if (!flag) return;
    for (Verb v : allowed)
      if (v == o.verb) return;
    throw UsageError(std::string(name) + " does not apply to '" + toString(o.verb) + "'");
  };
  only(o.watch, "--watch", {Verb::Status});
  only(o.json, "--json", {Verb::Status});
  only(o.count.has_value(), "--count", {Verb::Status});
  only(o.relative, "--relative", {Verb::Move});
  only(o.lead_given, "--lead", {Verb::Track});
  only(o.valid_for_s.has_value(), "--valid-for",
       {Verb::Enable, Verb::Disable, Verb::Move, Verb::Home, Verb::Pivot, Verb::Limits, Verb::Track,
        Verb::Stop, Verb::Abort, Verb::Clear});

  switch (o.verb) {
    case Verb::Move:
      parseMove(pos, o);
      break;
    case Verb::Limits:
      parseLimits(pos, o);
      break;
    case Verb::Pivot:
      if (pos.size() != 3)
        throw UsageError("pivot: expected X Y Z with units (platform frame), e.g. pivot 0 0 500mm");
      for (int k = 0; k < 3; ++k) o.pivot[k] = parseQuantity(pos[k], Dimension::Length, 0, pos[k]);
      break;
    case Verb::Track:
      if (pos.size() != 1) throw UsageError("track: expected one CSV file");
      o.track_file = pos[0];
      break;
    default:
      if (!pos.empty())
        throw UsageError("'" + pos[0] + "': '" + toString(o.verb) + "' takes no arguments");
  }
  if (o.domain < 0) {
    if (!env_domain)
      throw UsageError(
          "no DDS domain: give --domain N or set HEXAPOD_DOMAIN (hexapod-run prints its domain)");
    double d = 0;
    if (!parseNumber(env_domain, d) || d != std::floor(d) || d < 0 || d > 232)
      throw UsageError(std::string("HEXAPOD_DOMAIN='") + env_domain + "': expected 0..232");
    o.domain = static_cast<int>(d);
  }
  if (o.verb == Verb::Status && !o.timeout_given) o.timeout_s = 5;
  return o;
}

std::string defaultSender(const std::string& host, long pid) {
  const std::string head = "hexapodctl@", tail = ":" + std::to_string(pid);
  const std::size_t room =
      kMaxSender > head.size() + tail.size() ? kMaxSender - head.size() - tail.size() : 0;
  return head + host.substr(0, room) + tail;
}

std::string usage() {
  return R"(usage: hexapodctl [options] COMMAND [ARGS]

Commands the hexapod over DDS (the TCS interface: hexapod/HexapodCommand, CommandAck,
HexapodStatus, TrackTarget) and waits for the acknowledgement.

commands:
  status                 print the current status (the durable HexapodStatus) and exit
    --watch [--count N]  one line per status sample until Ctrl-C (or N samples)
    --json               one JSON object per sample (SI units)
  enable | disable       close the loop at the estimated pose / controlled stop, then hold
  move AXIS=VALUE...     straight-line move, user frame; axes x y z (m, mm, um) and
                         rx ry rz (rad, mrad, urad, deg, arcsec; fixed base axes,
                         R = Rz Ry Rx); absolute: axes not given are 0
    --relative           offset from the current target instead
  home                   move to the user-frame origin
  pivot X Y Z            new pivot point, platform frame, e.g. pivot 0 0 500mm
  limits KEY=VALUE...    vel= acc= jerk= (mm/s, mm/s^2, mm/s^3 ...), rvel= racc= rjerk=
                         (deg/s ...), wx= wy= wz= (workspace half range), wrot= (angle);
                         0 keeps the active value
  track FILE             follow a CSV of time-tagged poses: header t_s (or t_ms) and any
                         of x_m y_m z_m (or _mm, _um), rx_rad ry_rad rz_rad (or _mrad,
                         _urad, _deg, _arcsec); times from the start of the stream
    --lead S             send each sample S seconds before its time (default 0.2)
  stop                   controlled, jerk-limited stop, then hold
  abort                  immediate safe state (hold / brake)
  clear                  clear a fault (to disabled)

options:
  --domain N             DDS domain id (default $HEXAPOD_DOMAIN)
  --profile FILE         Fast DDS XML profiles (default deploy/qos/single_host.xml)
  --timeout S            wait this long for the final acknowledgement (default 60;
                         status: for the first sample, default 5)
  --sender NAME          sender identity (default hexapodctl@host:pid)
  --valid-for S          the command expires S seconds after it is sent
  --no-wait              return after the first acknowledgement (ACCEPTED)

exit codes:
  0  completed           1  rejected (the reason is printed)
  2  failed (stopped, aborted, fault)
  3  timed out (no planner, no acknowledgement, no status)
  4  DDS / QoS profile setup error
  64 usage error
)";
}

}  // namespace hexapod::ctl
