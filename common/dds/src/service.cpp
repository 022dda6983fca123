#include "hexapod/dds/service.hpp"

#include "hexapod/cli/app.hpp"
#include "hexapod/config/text_proto.hpp"
#include "service_common.pb.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>

namespace hexapod::dds {

std::string resolvePath(const std::string& config_file, const std::string& rel) {
  namespace fs = std::filesystem;
  if (rel.empty()) return rel;
  fs::path p(rel);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (fs::absolute(config_file).parent_path() / p).lexically_normal().string();
}

ServiceContext resolveContext(const std::string& name, const ServiceArgs& args,
                              const config::ServiceCommon& common, const TextProtoLocations& where,
                              const std::string& prefix) {
  ServiceContext ctx;
  ctx.name = name;
  ctx.config_file = args.config_file;
  ctx.node.name = name;
  if (args.domain_id >= 0) {
    ctx.node.domain_id = args.domain_id;
  } else {
    where.check(common.has_domain_id(), prefix + ".domain_id", "missing (DDS domain id 0..232)");
    where.check(common.domain_id() <= 232, prefix + ".domain_id",
                "DDS domain id " + std::to_string(common.domain_id()) + " outside 0..232");
    ctx.node.domain_id = static_cast<int>(common.domain_id());
  }
  if (!args.profile_file.empty()) {
    ctx.node.profile_file =
        std::filesystem::absolute(args.profile_file).lexically_normal().string();
  } else {
    where.check(!common.qos_profile_file().empty(), prefix + ".qos_profile_file",
                "missing (Fast DDS XML profiles file)");
    ctx.node.profile_file = resolvePath(args.config_file, common.qos_profile_file());
    where.check(std::filesystem::is_regular_file(ctx.node.profile_file),
                prefix + ".qos_profile_file", "file not found: " + ctx.node.profile_file);
  }
  if (!common.participant_profile().empty())
    ctx.node.participant_profile = common.participant_profile();
  {
    const std::string dir = !args.security_dir.empty()
                                ? std::filesystem::absolute(args.security_dir).string()
                                : resolvePath(args.config_file, common.security_dir());
    const std::string identity = !args.identity.empty()       ? args.identity
                                 : !common.identity().empty() ? common.identity()
                                                              : name;
    if (!dir.empty()) {
      const std::string field = args.security_dir.empty() ? prefix + ".security_dir" : "--security";
      where.check(std::filesystem::is_directory(dir), field,
                  "not a directory of identity files: " + dir);
      try {
        ctx.node.security = security::identityFiles(dir, identity);
      } catch (const security::SecurityError& e) {
        where.fail(args.identity.empty() ? prefix + ".identity" : "--identity", e.what());
      }
    }
  }
  where.check(std::isfinite(common.clock_offset_warn_s()) && common.clock_offset_warn_s() >= 0,
              prefix + ".clock_offset_warn_s", "must be >= 0 s (0: not watched)");
  ctx.clock_offset_warn_s =
      args.clock_offset_warn_s >= 0 ? args.clock_offset_warn_s : common.clock_offset_warn_s();
  ctx.heartbeat_hz = common.heartbeat_hz() == 0 ? 10.0 : common.heartbeat_hz();
  where.check(ctx.heartbeat_hz >= 0.1 && ctx.heartbeat_hz <= 1000, prefix + ".heartbeat_hz",
              "must be within 0.1..1000 Hz");
  const std::string clock = args.clock.empty() ? common.clock() : args.clock;
  try {
    ctx.clock = parseClockMode(clock);
  } catch (const std::invalid_argument& e) {
    where.fail(prefix + ".clock", e.what());
  }
  where.check(common.realtime_priority() <= 99, prefix + ".realtime_priority",
              "must be within 0..99");
  ctx.node.realtime_priority = args.realtime_priority >= 0
                                   ? args.realtime_priority
                                   : static_cast<int>(common.realtime_priority());
  for (int i = 0; i < common.cpus_size(); ++i)
    where.check(common.cpus(i) < 1024, prefix + ".cpus",
                "CPU " + std::to_string(common.cpus(i)) + " is not a CPU number 0..1023");
  where.check(!common.idle_poll() || common.cpus_size() > 0, prefix + ".idle_poll",
              "needs cpus (it polls those CPUs; polling every CPU would take the whole machine)");
  if (args.cpus_given) {
    ctx.node.cpus = args.cpus;
  } else {
    ctx.node.cpus.assign(common.cpus().begin(), common.cpus().end());
  }
  ctx.node.idle_poll = common.idle_poll();
  // Lockstep runs the loop as fast as the CPUs allow: with SCHED_FIFO it would starve every
  // other process (and hit the kernel's RT throttle), and pinned it would use fewer CPUs.
  // Real-time priority and the CPU plan are for real time only.
  if (ctx.clock == ClockMode::Lockstep) {
    ctx.node.realtime_priority = 0;
    ctx.node.cpus.clear();
    ctx.node.idle_poll = false;
  }
  ctx.log_dir = args.log_dir;
  ctx.log_level = !args.log_level.empty()      ? args.log_level
                  : common.log_level().empty() ? "info"
                                               : common.log_level();
  where.check(
      spdlog::level::from_str(ctx.log_level) != spdlog::level::off || ctx.log_level == "off",
      prefix + ".log_level", "unknown level \"" + ctx.log_level + "\"");
  return ctx;
}

void warnIfPlain(const ServiceContext& ctx) {
  if (ctx.node.security) {
    spdlog::info("DDS-Security: identity {} ({})", ctx.node.security->certificate,
                 ctx.node.security->permissions);
    return;
  }
  const char* line =
      "PLAIN DDS: no authentication, no access control, no signatures: any process on the "
      "network can read and command this service (development only; --security DIR or "
      "common.security_dir for DDS-Security)";
  spdlog::warn("{}", line);
  // Also on stderr when the log goes only to a file.
  if (!ctx.log_dir.empty()) std::fprintf(stderr, "%s: WARNING: %s\n", ctx.name.c_str(), line);
}

int configChecked(const ServiceContext& ctx) {
  if (ctx.node.security) {
    try {
      security::checkIdentity(*ctx.node.security);
    } catch (const security::SecurityError& e) {
      throw ConfigError(ctx.config_file, std::string("DDS-Security identity: ") + e.what());
    }
  }
  std::printf("%s: configuration OK: %s\n", ctx.name.c_str(), ctx.config_file.c_str());
  return kExitOk;
}

std::vector<int> configuredCpus(const std::string& config_file) {
  config::ServiceCommonOnly m;
  loadTextProtoPart(config_file, m);  // the service's own fields are skipped
  return {m.common().cpus().begin(), m.common().cpus().end()};
}

namespace {

// The shared options and the service's own on one CLI11 App. Text values land in `a` directly;
// the service's own are collected in `own` / `quantities` and copied to a.options only when
// given (load() tells "not given" from "given").
struct Parser {
  CLI::App app;
  std::string cpus;
  std::map<std::string, std::string> own;
  std::map<std::string, double> quantities;
  std::map<std::string, CLI::Option*> given;
  double offset_warn_s = std::numeric_limits<double>::quiet_NaN();  // no default shown
  CLI::Option* given_offset = nullptr;

  Parser(const char* name, const std::string& description) : app(description, name) {
    cli::applyConventions(app);
  }
};

void addShared(Parser& p, ServiceArgs& a) {
  CLI::App& app = p.app;
  app.add_option("--config", a.config_file, "The service's configuration file (text protobuf)")
      ->required()
      ->type_name("FILE");
  cli::addDomain(app, a.domain_id, "DDS domain id (0-232); default: the config's common.domain_id");
  app.add_option("--profile", a.profile_file,
                 "Fast DDS XML profiles file; default: the config's common.qos_profile_file")
      ->type_name("FILE");
  app.add_option("--clock", a.clock,
                 "realtime (the wall clock) or lockstep (paced by the simulator); default: the "
                 "config's common.clock")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->type_name("CLOCK");
  app.add_option("--log-dir", a.log_dir, "Also log to DIR/<service>.log; default: console only")
      ->type_name("DIR");
  app.add_option("--log-level", a.log_level,
                 "Log level; default: the config's common.log_level, else info")
      ->check(CLI::IsMember(
          {"trace", "debug", "info", "warn", "warning", "err", "error", "critical", "off"}))
      ->type_name("LEVEL");
  app.add_option("--rt-priority", a.realtime_priority,
                 "SCHED_FIFO priority of the loop threads; default: the config's "
                 "common.realtime_priority (0 there: none)")
      ->check(CLI::Range(1, 99))
      ->type_name("PRIORITY");
  p.given_offset = cli::addQuantity(
      app, "--clock-offset-warn", p.offset_warn_s, cli::Dimension::Time,
      "Warn in Health when a peer's heartbeat shows a clock offset (+ latency) above this, e.g. "
      "5ms; 0: not watched; default: the config's common.clock_offset_warn_s",
      {0, 0.0, std::numeric_limits<double>::infinity(), "s"});
  app.add_option("--cpus", p.cpus,
                 "CPUs for the service's threads, e.g. 1,3 or 2-3, or any (no pinning, no idle "
                 "poll); default: the config's common.cpus")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            try {
              (void)parseCpuList(v);
            } catch (const std::invalid_argument& e) {
              return e.what();
            }
            return {};
          },
          "", "cpus"))
      ->type_name("LIST|any");
  app.add_option("--security", a.security_dir,
                 "DDS-Security: directory of the identity files (tools/hexapod-pki layout); "
                 "default: the config's common.security_dir (empty: plain DDS, with a warning)")
      ->type_name("DIR");
  app.add_option("--identity", a.identity,
                 "DDS-Security: the identity in that directory; default: the config's "
                 "common.identity, else the service's name")
      ->type_name("NAME");
  app.add_flag("--check-config", a.check_config,
               "Validate the configuration and the files it names (profiles, geometry), then "
               "exit: 0 valid, 3 not (the error on stderr); starts no DDS");
}

void addOwn(Parser& p, const std::vector<ServiceOption>& options) {
  for (const auto& o : options) {
    const std::string desc = o.description.empty() ? o.name : o.description;
    if (o.kind == ServiceOption::Kind::Quantity) {
      cli::QuantitySpec spec;
      spec.min = o.min;
      spec.max = o.max;
      spec.unit = o.unit;
      p.quantities[o.name] = std::numeric_limits<double>::quiet_NaN();  // no default shown
      p.given[o.name] =
          cli::addQuantity(p.app, o.name, p.quantities[o.name], o.dimension, desc, spec);
    } else {
      p.given[o.name] = p.app.add_option(o.name, p.own[o.name], desc)->type_name(o.value_name);
    }
  }
}

}  // namespace

std::optional<int> parseServiceArgs(const char* name, const std::vector<std::string>& args,
                                    const std::vector<ServiceOption>& options,
                                    const std::string& description, ServiceArgs& a,
                                    std::ostream& out, std::ostream& err) {
  Parser p(name, description);
  addShared(p, a);
  addOwn(p, options);
  if (auto rc = cli::parse(p.app, args, {out, err})) return rc;
  if (p.given_offset && p.given_offset->count() > 0) a.clock_offset_warn_s = p.offset_warn_s;
  if (!p.cpus.empty()) {
    a.cpus = parseCpuList(p.cpus);
    a.cpus_given = true;
  }
  for (const auto& [opt, o] : p.given) {
    if (o->count() == 0) continue;
    if (p.quantities.count(opt)) {
      char text[40];
      std::snprintf(text, sizeof text, "%.17g", p.quantities[opt]);
      a.options[opt] = text;
    } else {
      a.options[opt] = p.own[opt];
    }
  }
  return std::nullopt;
}

int serviceMain(const char* name, int argc, char** argv,
                const std::function<int(const ServiceArgs&)>& body,
                const std::vector<ServiceOption>& options, const std::string& description) {
  ServiceArgs args;
  const std::vector<std::string> given(argv + std::min(argc, 1), argv + argc);
  if (auto rc = parseServiceArgs(name, given, options, description, args, std::cout, std::cerr))
    return *rc;
  blockStopSignals();
  try {
    return body(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\nRun '%s --help' for the options.\n", name, e.what(), name);
    return kExitUsage;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: configuration error: %s\n", name, e.what());
    spdlog::error("configuration error: {}", e.what());
    return kExitConfig;
  } catch (const DdsError& e) {
    std::fprintf(stderr, "%s: DDS error: %s\n", name, e.what());
    spdlog::error("DDS error: {}", e.what());
    return kExitDds;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    spdlog::error("error: {}", e.what());
    return kExitError;
  }
}

// ---------------------------------------------------------------- ServiceHealth

std::vector<std::unique_ptr<Reader<msg::Health>>> healthReaders(Node& node,
                                                                const std::string& qos_kind,
                                                                Reader<msg::Health>::Callback cb,
                                                                const std::string& skip) {
  std::vector<std::unique_ptr<Reader<msg::Health>>> readers;
  for (const char* service : topic::kHealthPublishers) {
    if (skip == service) continue;
    try {
      readers.push_back(node.reader<msg::Health>(
          topic::healthTopic(service), qos_kind,
          [cb, service](const msg::Health& h, const fdds::SampleInfo& info) {
            if (std::strcmp(h.service().c_str(), service) == 0) cb(h, info);
          }));
    } catch (const DdsError& e) {
      spdlog::warn("Health of {} not read: {}", service, e.what());
    }
  }
  return readers;
}

ServiceHealth::ServiceHealth(Node& node, std::string service, double rate_hz,
                             double clock_offset_warn_s)
    : service_(std::move(service)),
      writer_(node.writer<msg::Health>(topic::healthTopic(service_), qos::kHealth)),
      period_(std::chrono::nanoseconds(static_cast<long long>(1e9 / rate_hz))),
      last_time_(std::chrono::steady_clock::now()) {
  msg_.service(service_);
  if (clock_offset_warn_s > 0) {
    offsets_ = std::make_unique<ClockOffsets>(clock_offset_warn_s);
    // Only the stamp and the arrival: nothing else of the peers' Health is used here.
    peers_ = healthReaders(
        node, qos::kHealth,
        [this](const msg::Health& h, const fdds::SampleInfo&) {
          const std::uint64_t now = wallNs();
          if (h.state() == msg::STATE_STOPPING)
            offsets_->forget(h.service().to_string());
          else
            offsets_->onHeartbeat(h.service().to_string(), h.publish_time_ns(), now);
        },
        service_);
  }
  publish();
  thread_ = std::thread([this] { loop(); });
}

ServiceHealth::~ServiceHealth() {
  {
    std::lock_guard<std::mutex> l(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  state_ = msg::STATE_STOPPING;
  publish();
}

const char* toString(msg::HealthReason reason) noexcept {
  switch (reason) {
    case msg::REASON_NONE:
      return "";
    case msg::REASON_WAITING_FOR_INPUT:
      return "waiting for input";
    case msg::REASON_INPUT_MISSING:
      return "input missing";
    case msg::REASON_SENSOR_CHANNEL:
      return "sensor channel bad";
    case msg::REASON_POSE_INVALID:
      return "pose estimate invalid";
    case msg::REASON_CONTROL_FAULT:
      return "control law fault";
    case msg::REASON_PLANNER_FAULT:
      return "planner fault";
    case msg::REASON_BRAKED:
      return "brakes on";
    case msg::REASON_SERVICE_SPECIFIC:
      return "see error code";
    case msg::REASON_ACTUATOR_FAULT:
      return "actuator fault";
  }
  return "unknown reason";
}

void ServiceHealth::set(msg::LifecycleState state, std::uint32_t code, std::string_view text) {
  set(state, code == 0 ? msg::REASON_NONE : msg::REASON_SERVICE_SPECIFIC, code, text);
}

void ServiceHealth::set(msg::LifecycleState state, msg::HealthReason reason, std::uint32_t code,
                        std::string_view text) {
  if (text.empty()) text = toString(reason);
  text = text.substr(0, 160);
  {
    std::lock_guard<std::mutex> l(mutex_);
    if (state == state_.load() && reason == reason_ && code == code_ && text == text_) return;
    static const char* names[] = {"STARTING", "STANDBY", "DISABLED",
                                  "ENABLED",  "FAULT",   "STOPPING"};
    const auto idx = static_cast<unsigned>(state);
    if (state != state_.load())
      spdlog::info("state {} -> {}{}{}", names[static_cast<unsigned>(state_.load()) % 6],
                   names[idx % 6], text.empty() ? "" : ": ", text);
    state_ = state;
    reason_ = reason;
    code_ = code;
    text_.assign(text);  // only here, at a change
    if (systemd::enabled()) systemd::status(systemd::statusText(names[idx % 6], text_));
  }
  publish();
}

void ServiceHealth::publish() {
  std::lock_guard<std::mutex> l(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const auto cycles = cycles_.load(std::memory_order_relaxed);
  const double dt = std::chrono::duration<double>(now - last_time_).count();
  if (dt > 0.05) {
    msg_.loop_rate_hz(static_cast<double>(cycles - last_cycles_) / dt);
    last_cycles_ = cycles;
    last_time_ = now;
  }
  msg_.state(state_.load());
  msg_.reason(reason_);
  msg_.error_code(code_);
  msg_.text(text_);
  msg_.counter(msg_.counter() + 1);
  msg_.cycles(cycles);
  msg_.overruns(overruns_.load(std::memory_order_relaxed));
  if (offsets_) {
    const auto w = offsets_->worst();
    msg_.peer_clock_offset_s(w.offset_s);
    msg_.peer_clock_offset_from(w.peer);
    msg_.clock_offset_warning(w.warning);
    if (w.warning != offset_warning_)
      spdlog::warn("clock offset against {}: {:.6f} s (offset + latency) {} the bound", w.peer,
                   w.offset_s, w.warning ? "above" : "back within");
    offset_warning_ = w.warning;
  }
  writer_->write(msg_);
}

void ServiceHealth::loop() {
  std::unique_lock<std::mutex> l(mutex_);
  while (!quit_) {
    if (cv_.wait_for(l, period_, [&] { return quit_; })) break;
    l.unlock();
    publish();
    // The health thread runs even when the loop is stuck: ping only while the loop moves.
    if (watchdog_.due(alive_.load(std::memory_order_relaxed))) systemd::watchdog();
    l.lock();
  }
}

}  // namespace hexapod::dds
