#pragma once
// What every service shares: command line, the common config block, the lifecycle published
// on the Health topic (heartbeat), and a uniform main() wrapper (exit codes below).
#include "hexapod/dds/clock.hpp"
#include "hexapod/dds/clock_offsets.hpp"
#include "hexapod/dds/logging.hpp"
#include "hexapod/dds/node.hpp"
#include "hexapod/dds/signals.hpp"
#include "hexapod/dds/systemd.hpp"

#include "hexapod/cli/quantity.hpp"

#include <atomic>
#include <condition_variable>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <vector>

namespace hexapod {
class TextProtoLocations;
namespace config {
class ServiceCommon;
}
}  // namespace hexapod

namespace hexapod::dds {

/// Exit codes of every service.
enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,   ///< unexpected error at run time
  kExitUsage = 2,   ///< bad command line
  kExitConfig = 3,  ///< bad configuration file (message names file, line and field)
  kExitDds = 4,     ///< DDS could not be set up (profiles file, participant, entities)
};

/// An option of one service only, beside the shared ones: `--name VALUE` (e.g. the recorder's
/// `--output DIR`), parsed by the same command line (CLI11): listed in --help with its
/// description, a misspelling named with the closest option. Its value is kept as text in
/// ServiceArgs::options; a Quantity is checked against the unit grammar and range while parsing
/// and arrives there as its SI value, a plain number (for a Time option "2min" arrives as
/// "120"; "2m", a length, and a bare "2" are refused). The service's load() checks the rest and
/// throws UsageError naming it.
struct ServiceOption {
  enum class Kind { Text, Path, Quantity };
  std::string name;         ///< "--output"
  std::string value_name;   ///< "DIR" (help; DIR, FILE and PATH complete file names)
  std::string description;  ///< one line for --help and the man page
  Kind kind = Kind::Text;
  cli::Dimension dimension = cli::Dimension::Time;        ///< Quantity: what it measures
  double min = -std::numeric_limits<double>::infinity();  ///< Quantity: SI range
  double max = std::numeric_limits<double>::infinity();
  std::string unit;  ///< Quantity: the unit shown in help and errors ("s")

  static ServiceOption text(std::string name, std::string value_name, std::string description,
                            Kind kind = Kind::Text) {
    ServiceOption o;
    o.name = std::move(name);
    o.value_name = std::move(value_name);
    o.description = std::move(description);
    o.kind = kind;
    return o;
  }
  static ServiceOption quantity(std::string name, std::string value_name, std::string description,
                                cli::Dimension dim, double min, double max, std::string unit) {
    ServiceOption o =
        text(std::move(name), std::move(value_name), std::move(description), Kind::Quantity);
    o.dimension = dim;
    o.min = min;
    o.max = max;
    o.unit = std::move(unit);
    return o;
  }
};

/// A bad command-line value found after parsing (a service's own option): exit kExitUsage.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Command line shared by every service (`<service> --help` lists each with its description):
///   <service> --config FILE [--domain N] [--profile FILE] [--clock realtime|lockstep]
///             [--log-dir DIR] [--log-level LEVEL] [--rt-priority 1..99] [--cpus LIST|any]
///             [--check-config] [the service's own options] [--help] [--version]
struct ServiceArgs {
  std::string config_file;
  int domain_id = -1;        ///< -1: from the config
  std::string profile_file;  ///< empty: from the config
  std::string clock;         ///< empty: from the config
  std::string log_dir;       ///< empty: console only
  std::string log_level;
  int realtime_priority = -1;       ///< -1: from the config
  double clock_offset_warn_s = -1;  ///< --clock-offset-warn, s; -1: from the config
  bool cpus_given = false;  ///< --cpus: overrides the config's cpus ("any": none, no idle poll)
  std::vector<int> cpus;
  std::map<std::string, std::string> options;  ///< the service's own options given: name -> value
  bool check_config = false;  ///< --check-config: validate the config (and what it names), exit
  std::string security_dir;   ///< --security DIR: DDS-Security identities; empty: from the config
  std::string identity;       ///< --identity NAME; empty: from the config, else the service name
};

/// Everything resolved and validated from args + config.
struct ServiceContext {
  std::string name;
  std::string config_file;
  NodeOptions node;
  ClockMode clock = ClockMode::RealTime;
  double heartbeat_hz = 10;
  double clock_offset_warn_s = 0;  ///< 0: peers' clock offsets not watched
  std::string log_dir;
  std::string log_level = "info";
};

/// The `common.cpus` of a service's config file, its other fields skipped: for tools that follow
/// a service's placement. Throws std::runtime_error when the file cannot be read or parsed.
std::vector<int> configuredCpus(const std::string& config_file);

/// Resolves `rel` against the directory of `config_file` (absolute paths are kept).
std::string resolvePath(const std::string& config_file, const std::string& rel);

/// Validates the common block (throws ConfigError naming file:line:field, e.g. a missing
/// domain id or profile file) with the command-line overrides applied.
ServiceContext resolveContext(const std::string& name, const ServiceArgs& args,
                              const config::ServiceCommon& common, const TextProtoLocations& where,
                              const std::string& field_prefix = "common");

/// main() of every service: parses the command line (the shared options and `options`, the
/// service's own; hexapod::cli's conventions: --help on stdout, --version, exit 2 naming a bad
/// option), blocks SIGINT/SIGTERM (before any DDS thread exists), runs `body`, and maps
/// exceptions to exit codes with one clear message on stderr (UsageError -> kExitUsage,
/// ConfigError -> kExitConfig, DdsError -> kExitDds). `description`: one line for --help.
int serviceMain(const char* name, int argc, char** argv,
                const std::function<int(const ServiceArgs&)>& body,
                const std::vector<ServiceOption>& options = {},
                const std::string& description = {});

/// The exit code of parsing `args` (after the program name) as service `name`'s command line
/// into `out`: nullopt to carry on, 0 after --help / --version, kExitUsage after an error
/// (printed on `err`). What serviceMain does first; tests call it directly.
std::optional<int> parseServiceArgs(const char* name, const std::vector<std::string>& args,
                                    const std::vector<ServiceOption>& options,
                                    const std::string& description, ServiceArgs& a,
                                    std::ostream& out, std::ostream& err);

/// The loud line of a service on plain DDS (no ctx.node.security): a warning in its log and on
/// stderr, once at start.
void warnIfPlain(const ServiceContext& ctx);

/// What --check-config prints (stdout: "<service>: configuration OK: <file>") and returns (0).
int configChecked(const ServiceContext& ctx);

/// The whole main() of a service: serviceMain around "load and validate the config (which
/// fills the context), start logging, create the participant, construct the service, stop it on
/// SIGINT/SIGTERM, run it". Service(Node&, const ServiceContext&, const Params&) with run() and
/// stop(); load(const ServiceArgs&, ServiceContext&) -> Params. A run() that returns an int
/// gives the exit code (e.g. the recorder's 1 when the recording could not be fully written).
/// --check-config stops after load (exit 0, or 3 with the error). Under systemd (Type=notify)
/// it sends READY=1 once the service is constructed and STOPPING=1 on the stop signal.
template <class Service, class LoadConfig>
int runService(const char* name, int argc, char** argv, LoadConfig load,
               const std::vector<ServiceOption>& options = {},
               const std::string& description = {}) {
  return serviceMain(
      name, argc, argv,
      [&](const ServiceArgs& args) {
        ServiceContext ctx;
        const auto params = load(args, ctx);
        if (args.check_config) return configChecked(ctx);
        setupLogging(ctx.name, ctx.log_dir, ctx.log_level);
        warnIfPlain(ctx);
        Node node(ctx.node);
        Service service(node, ctx, params);
        onStopSignal([&] {
          systemd::stopping();
          service.stop();
        });
        systemd::ready();
        if constexpr (std::is_same_v<decltype(service.run()), int>) {
          return service.run();
        } else {
          service.run();
          return 0;
        }
      },
      options, description);
}

/// Text of a Health reason code (what Health.text says when the service gives none).
const char* toString(msg::HealthReason reason) noexcept;

/// Readers of the Health topics of every known publisher (topic::kHealthPublishers) but
/// `skip`, with QoS `qos_kind`, calling `cb` for each sample whose `service` names its topic's
/// service (one that claims another name is dropped: on plain DDS anybody may write any topic).
/// A reader that cannot be created (its grant) is left out with a warning.
std::vector<std::unique_ptr<Reader<msg::Health>>> healthReaders(Node& node,
                                                                const std::string& qos_kind,
                                                                Reader<msg::Health>::Callback cb,
                                                                const std::string& skip = {});

/// Lifecycle state and loop counters, published on the service's Health topic
/// (topic::healthTopic(service), keyed by service) at a steady
/// rate and at once on every change. Thread-safe; cycle() is lock-free (callable from the loop).
class ServiceHealth {
 public:
  /// `clock_offset_warn_s` > 0: also reads the other services' Health and reports the worst
  /// clock offset it sees (clock_offsets.hpp) in its own, with a warning above the bound.
  ServiceHealth(Node& node, std::string service, double rate_hz, double clock_offset_warn_s = 0);
  ~ServiceHealth();  ///< publishes STATE_STOPPING, stops the heartbeat thread
  ServiceHealth(const ServiceHealth&) = delete;
  ServiceHealth& operator=(const ServiceHealth&) = delete;

  /// Publishes at once if anything changed; logs transitions. `text` empty: toString(reason).
  /// When nothing changed it only compares (no allocation): callable every cycle.
  void set(msg::LifecycleState state, msg::HealthReason reason, std::uint32_t error_code = 0,
           std::string_view text = {});
  /// The form before the reason code (kept so callers migrate one by one): reason
  /// REASON_NONE when error_code is 0, else REASON_SERVICE_SPECIFIC.
  void set(msg::LifecycleState state, std::uint32_t error_code = 0, std::string_view text = {});
  msg::LifecycleState state() const { return state_.load(); }
  void cycle(bool overrun = false) noexcept {
    cycles_.fetch_add(1, std::memory_order_relaxed);
    if (overrun) overruns_.fetch_add(1, std::memory_order_relaxed);
  }
  /// The service's loop thread woke and got through (call it every wake, e.g. after its timed
  /// wait): the systemd watchdog is fed only while this moves (systemd::WatchdogGate).
  void alive() noexcept { alive_.fetch_add(1, std::memory_order_relaxed); }
  /// Overruns that are not cycles of their own (the recorder: samples dropped or missing).
  void overrun(std::uint64_t n) noexcept { overruns_.fetch_add(n, std::memory_order_relaxed); }

 private:
  void publish();
  void loop();

  std::string service_;
  std::unique_ptr<Writer<msg::Health>> writer_;
  std::unique_ptr<ClockOffsets> offsets_;
  std::vector<std::unique_ptr<Reader<msg::Health>>> peers_;  // last: it calls into offsets_
  bool offset_warning_ = false;
  std::chrono::nanoseconds period_;
  std::atomic<msg::LifecycleState> state_{msg::STATE_STARTING};
  std::atomic<std::uint64_t> cycles_{0}, overruns_{0}, alive_{0};
  systemd::WatchdogGate watchdog_;  // health thread only
  std::mutex mutex_;                // guards text_, code_, reason_, msg_, writes
  std::condition_variable cv_;
  bool quit_ = false;
  std::uint32_t code_ = 0;
  msg::HealthReason reason_ = msg::REASON_NONE;
  std::string text_;
  msg::Health msg_;
  std::uint64_t last_cycles_ = 0;
  std::chrono::steady_clock::time_point last_time_;
  std::thread thread_;
};

/// Lets DDS listener threads run a service's work until the service stops (create the readers
/// last, once everything the work uses exists); close() waits for a call in progress, and
/// nothing runs after it. It also serialises the listener with the service's timer thread.
class ListenerGate {
 public:
  void close() {
    std::lock_guard<std::mutex> l(m_);
    open_ = false;
  }
  /// Runs `f` under the gate's lock if it is open; false (and `f` not run) once closed.
  template <class F>
  bool run(F&& f) {
    std::lock_guard<std::mutex> l(m_);
    if (!open_) return false;
    f();
    return true;
  }

 private:
  std::mutex m_;
  bool open_ = true;
};

/// A stop flag with a wait: services' run() loops check stopRequested(); stop() is what the
/// signal thread calls.
class StopFlag {
 public:
  void request() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
  }
  bool requested() const { return stop_.load(); }
  /// Sleeps up to `d`; true if stop was requested.
  template <class D>
  bool waitFor(D d) {
    std::unique_lock<std::mutex> l(m_);
    return cv_.wait_for(l, d, [&] { return stop_.load(); });
  }

 private:
  std::atomic<bool> stop_{false};
  std::mutex m_;
  std::condition_variable cv_;
};

}  // namespace hexapod::dds
