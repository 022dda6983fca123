#include "hexapod/dds/service.hpp"

#include "hexapod/config/text_proto.hpp"
#include "service_common.pb.h"

#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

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

std::vector<int> configuredCpus(const std::string& config_file) {
  std::ifstream in(config_file);
  if (!in) throw std::runtime_error("cannot read " + config_file);
  std::stringstream text;
  text << in.rdbuf();
  config::ServiceCommonOnly m;
  google::protobuf::TextFormat::Parser parser;
  parser.AllowUnknownField(true);  // the service's own fields
  if (!parser.ParseFromString(text.str(), &m))
    throw std::runtime_error("cannot parse " + config_file);
  return {m.common().cpus().begin(), m.common().cpus().end()};
}

namespace {

void usage(const char* name, const std::vector<ServiceOption>& options) {
  std::string own;
  for (const auto& o : options) own += " [" + o.name + " " + o.value_name + "]";
  std::fprintf(
      stderr,
      "usage: %s --config FILE [--domain N] [--profile FILE] [--clock realtime|lockstep]\n"
      "          [--log-dir DIR] [--log-level LEVEL] [--rt-priority N] [--cpus LIST|any]\n%s%s%s",
      name, own.empty() ? "" : "         ", own.c_str(), own.empty() ? "" : "\n");
}

// A whole decimal integer within lo..hi (strtol alone takes "", "5x" and " 5").
bool parseInt(const std::string& v, long lo, long hi, long& out) {
  if (v.empty() || !(std::isdigit(static_cast<unsigned char>(v[0])) || v[0] == '-')) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtol(v.c_str(), &end, 10);
  return errno == 0 && *end == '\0' && out >= lo && out <= hi;
}

bool parseArgs(const char* name, int argc, char** argv, const std::vector<ServiceOption>& options,
               ServiceArgs& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s: %s needs a value\n", name, k.c_str());
        return false;
      }
      out = argv[++i];
      return true;
    };
    std::string v;
    if (k == "--config") {
      if (!value(a.config_file)) return false;
    } else if (k == "--domain") {
      if (!value(v)) return false;
      long d = 0;
      if (!parseInt(v, 0, 232, d)) {
        std::fprintf(stderr, "%s: --domain %s: must be an integer 0..232\n", name, v.c_str());
        return false;
      }
      a.domain_id = static_cast<int>(d);
    } else if (k == "--profile") {
      if (!value(a.profile_file)) return false;
    } else if (k == "--clock") {
      if (!value(a.clock)) return false;
    } else if (k == "--log-dir") {
      if (!value(a.log_dir)) return false;
    } else if (k == "--rt-priority") {
      if (!value(v)) return false;
      long p = 0;
      if (!parseInt(v, 0, 99, p)) {
        std::fprintf(stderr, "%s: --rt-priority %s: must be an integer 0..99\n", name, v.c_str());
        return false;
      }
      a.realtime_priority = static_cast<int>(p);
    } else if (k == "--cpus") {
      if (!value(v)) return false;
      try {
        a.cpus = parseCpuList(v);
        a.cpus_given = true;
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "%s: --cpus: %s\n", name, e.what());
        return false;
      }
    } else if (k == "--log-level") {
      if (!value(a.log_level)) return false;
    } else if (std::any_of(options.begin(), options.end(),
                           [&](const ServiceOption& o) { return o.name == k; })) {
      if (!value(a.options[k])) return false;
    } else {
      std::fprintf(stderr, "%s: unknown argument '%s'\n", name, k.c_str());
      return false;
    }
  }
  if (a.config_file.empty()) {
    std::fprintf(stderr, "%s: --config FILE is required\n", name);
    return false;
  }
  return true;
}

}  // namespace

int serviceMain(const char* name, int argc, char** argv,
                const std::function<int(const ServiceArgs&)>& body,
                const std::vector<ServiceOption>& options) {
  ServiceArgs args;
  if (!parseArgs(name, argc, argv, options, args)) {
    usage(name, options);
    return kExitUsage;
  }
  blockStopSignals();
  try {
    return body(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    usage(name, options);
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

ServiceHealth::ServiceHealth(Node& node, std::string service, double rate_hz)
    : service_(std::move(service)),
      writer_(node.writer<msg::Health>(topic::kHealth, qos::kHealth)),
      period_(std::chrono::nanoseconds(static_cast<long long>(1e9 / rate_hz))),
      last_time_(std::chrono::steady_clock::now()) {
  msg_.service(service_);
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
  writer_->write(msg_);
}

void ServiceHealth::loop() {
  std::unique_lock<std::mutex> l(mutex_);
  while (!quit_) {
    if (cv_.wait_for(l, period_, [&] { return quit_; })) break;
    l.unlock();
    publish();
    l.lock();
  }
}

}  // namespace hexapod::dds
