#include "console.hpp"

#include "recordings.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace hexapod::console {

namespace {

std::string senderName() {
  char host[64] = {0};
  gethostname(host, sizeof host - 1);
  const std::string pid = ":" + std::to_string(getpid());
  std::string h(host);
  const std::size_t room = 32 - std::string("console@").size() - pid.size();
  if (h.size() > room) h.resize(room);
  return "console@" + h + pid;
}

// A copy for the frame: the acks and events the page may have missed, the rest the newest.
constexpr std::size_t kMaxKinds = 256;

}  // namespace

Console::Console(dds::Node& node, const dds::ServiceContext& ctx, const ConsoleSettings& settings)
    : ctx_(ctx),
      settings_(settings),
      token_(makeToken()),
      health_(node, ctx.name, ctx.heartbeat_hz, ctx.clock_offset_warn_s),
      client_(node, senderName()) {
  ServerOptions so;
  so.bind_address = settings_.bind_address;
  so.port = settings_.port;
  so.www_dir = settings_.www_dir;
  so.javascript_dir = settings_.javascript_dir;
  so.max_clients = settings_.max_clients;
  so.remote_view = settings_.remote_view;
  so.token = token_;
  ServerHooks hooks;
  hooks.hello = [this](bool can_command) { return hello(can_command); };
  hooks.message = [this](bool can_command, const std::string& text) {
    return onMessage(can_command, text);
  };
  hooks.api = [this](const std::string& name, const std::string& target) {
    return api(name, target);
  };
  server_ = std::make_unique<Server>(so, std::move(hooks));

  namespace t = dds::topic;
  namespace q = dds::qos;
  using dds::fdds::SampleInfo;
  auto now = [] { return dds::wallNs(); };
  r_state_ = node.reader<msg::PlatformState>(
      t::kPlatformState, q::kMonitor, [this, now](const msg::PlatformState& s, const SampleInfo&) {
        const auto t_ns = now();
        std::lock_guard<std::mutex> l(m_);
        latest_.state = s;
        latest_.state_recv_ns = t_ns;
      });
  r_sensors_ = node.reader<msg::SensorLengths>(
      t::kSensorLengths, q::kMonitor, [this](const msg::SensorLengths& s, const SampleInfo&) {
        std::lock_guard<std::mutex> l(m_);
        latest_.sensors = s;
      });
  r_setpoint_ = node.reader<msg::Setpoint>(t::kSetpoint, q::kMonitor,
                                           [this](const msg::Setpoint& s, const SampleInfo&) {
                                             std::lock_guard<std::mutex> l(m_);
                                             latest_.setpoint = s;
                                           });
  r_command_ = node.reader<msg::ActuatorCommand>(
      t::kActuatorCommand, q::kMonitor,
      [this, now](const msg::ActuatorCommand& c, const SampleInfo&) {
        const auto t_ns = now();
        std::lock_guard<std::mutex> l(m_);
        latest_.command = c;
        latest_.addLatency(c, t_ns);
      });
  r_feedback_ = node.reader<msg::ActuatorFeedback>(
      t::kActuatorFeedback, q::kMonitor, [this](const msg::ActuatorFeedback& f, const SampleInfo&) {
        std::lock_guard<std::mutex> l(m_);
        latest_.feedback = f;
      });
  r_truth_ = node.reader<msg::SimTruth>(t::kSimTruth, q::kMonitor,
                                        [this](const msg::SimTruth& s, const SampleInfo&) {
                                          std::lock_guard<std::mutex> l(m_);
                                          latest_.truth = s;
                                        });
  r_status_ = node.reader<msg::HexapodStatus>(
      t::kHexapodStatus, q::kStatus, [this, now](const msg::HexapodStatus& s, const SampleInfo&) {
        const auto t_ns = now();
        std::lock_guard<std::mutex> l(m_);
        latest_.status = s;
        latest_.status_recv_ns = t_ns;
      });
  r_event_ = node.reader<msg::HexapodEvent>(t::kHexapodEvent, q::kEvent,
                                            [this](const msg::HexapodEvent& e, const SampleInfo&) {
                                              std::lock_guard<std::mutex> l(m_);
                                              latest_.addEvent(e);
                                            });
  r_ack_ = node.reader<msg::CommandAck>(
      t::kCommandAck, q::kCommand, [this, now](const msg::CommandAck& a, const SampleInfo&) {
        if (a.sender().to_string() != client_.sender()) return;  // someone else's
        const auto t_ns = now();
        std::lock_guard<std::mutex> l(m_);
        const auto it = kinds_.find(a.command_id());
        latest_.addAck(a, it == kinds_.end() ? msg::CMD_ENABLE : it->second, t_ns);
      });
  r_health_ =
      dds::healthReaders(node, q::kHealth, [this, now](const msg::Health& h, const SampleInfo&) {
        const auto t_ns = now();
        std::lock_guard<std::mutex> l(m_);
        latest_.health[h.service().to_string()] = HealthEntry{h, t_ns};
      });
}

Console::~Console() {
  // The readers go first (their callbacks use the rest); the server before the client.
  r_health_.clear();
  r_ack_.reset();
  r_event_.reset();
  r_status_.reset();
  r_truth_.reset();
  r_feedback_.reset();
  r_command_.reset();
  r_setpoint_.reset();
  r_sensors_.reset();
  r_state_.reset();
  server_.reset();
}

std::string Console::hello(bool can_command) const {
  Json h{{"type", "hello"},
         {"can_command", can_command},
         {"read_only_reason",
          can_command ? ""
                      : "read-only: no valid session token in this page's URL (open the URL "
                        "hexapod-console printed, or the one in <log-dir>/console.url)"},
         {"rate_hz", settings_.stream_rate_hz},
         {"sender", client_.sender()},
         {"domain", ctx_.node.domain_id},
         {"recordings", !settings_.recordings_dir.empty()},
         {"geometry", geometryJson(settings_.geometry)}};
  return h.dump();
}

std::string Console::onMessage(bool can_command, const std::string& text) {
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return refusalJson("", "not a JSON object").dump();
  const std::string type = j.value("type", "");
  if (type == "ping") return Json{{"type", "pong"}, {"t", j.value("t", 0.0)}}.dump();
  const std::string kind = j.contains("kind") && j.at("kind").is_string() ? j.at("kind") : "";
  if (type != "command") return refusalJson(kind, "unknown message type '" + type + "'").dump();
  if (!can_command)
    return refusalJson(kind,
                       "read-only: this page has no session token, nothing was sent (open the "
                       "URL hexapod-console printed, or <log-dir>/console.url)")
        .dump();
  msg::HexapodCommand c;
  try {
    c = parseCommand(j, dds::wallNs(), settings_.command_valid_for_s);
  } catch (const CommandError& e) {
    return refusalJson(kind, std::string("not sent: ") + e.what()).dump();
  }
  std::uint64_t id = 0;
  {
    // The kind is known before the first ack can arrive.
    std::lock_guard<std::mutex> l(m_);
    try {
      id = client_.send(c);
    } catch (const std::exception& e) {
      return refusalJson(kind, std::string("not sent: ") + e.what()).dump();
    }
    kinds_[id] = c.kind();
    while (kinds_.size() > kMaxKinds) kinds_.erase(kinds_.begin());
  }
  spdlog::info("sent {} (command {})", kindName(c.kind()), id);
  return Json{{"type", "sent"}, {"kind", kindName(c.kind())}, {"command_id", std::to_string(id)}}
      .dump();
}

std::optional<std::string> Console::api(const std::string& name, const std::string& target) const {
  const auto param = [&](const char* key) { return queryParam(target, key).value_or(""); };
  const std::string& dir = settings_.recordings_dir;
  if (dir.empty()) return std::nullopt;
  if (name == "recordings") return listRecordings(dir).dump();
  if (name == "recording/topics") return recordingTopics(dir, param("file")).dump();
  if (name == "recording/fields") return recordingFields(dir, param("file"), param("topic")).dump();
  if (name == "recording/series") {
    std::size_t max_points = 2000;
    if (const auto m = queryParam(target, "max_points")) {
      try {
        max_points = std::clamp<std::size_t>(std::stoul(*m), 10, 100000);
      } catch (const std::exception&) {
        throw RecordingRequestError("max_points '" + *m + "' is not a number");
      }
    }
    return recordingSeries(dir, param("file"), param("topic"), param("field"), max_points)
        .dump(-1, ' ', false, Json::error_handler_t::replace);
  }
  return std::nullopt;
}

void Console::writeUrlFile(const std::string& url) const {
  if (ctx_.log_dir.empty()) return;
  const std::string path = ctx_.log_dir + "/console.url";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << url << "\n";
    if (!out) {
      spdlog::warn("cannot write {}", tmp);
      return;
    }
  }
  // The token is a secret: only this user reads it. Renamed in, so a reader never sees half.
  std::filesystem::permissions(
      tmp, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  std::filesystem::rename(tmp, path);
}

void Console::run() {
  server_->start();
  const std::string host = settings_.bind_address == "0.0.0.0" || settings_.bind_address == "::"
                               ? "127.0.0.1"
                               : settings_.bind_address;
  const std::string url = consoleUrl(host.find(':') != std::string::npos ? "[" + host + "]" : host,
                                     server_->port(), token_);
  spdlog::info("console: {} (the token in it allows commanding; without it the page is read-only)",
               url);
  std::printf("hexapod-console: %s\n", url.c_str());
  std::fflush(stdout);
  writeUrlFile(url);
  health_.set(msg::STATE_ENABLED, msg::REASON_NONE, 0, "serving");

  Decimator tick(settings_.stream_rate_hz);
  std::uint64_t seq = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  while (!stop_.requested()) {
    const double now = seconds();
    if (!tick.due(now)) {
      stop_.waitFor(std::chrono::duration<double>(tick.next() - now));
      continue;
    }
    health_.alive();
    health_.cycle();
    // The TCS client queues status and events for hexapodctl's waits; the console has its own
    // readers for both: empty its queues.
    client_.latestStatus(std::chrono::steady_clock::now());
    client_.takeEvents();
    if (server_->stats().clients == 0) continue;  // nobody to send to
    Latest copy;
    {
      std::lock_guard<std::mutex> l(m_);
      copy = latest_;
      latest_.latency_max_us = latest_.latency_us;
    }
    auto frame = std::make_shared<const std::string>(
        buildFrame(copy, settings_.geometry, ++seq, dds::wallNs(), settings_.health_stale_s)
            .dump());
    server_->broadcast(std::move(frame));
  }
  const auto st = server_->stats();
  spdlog::info("console: {} frames sent, {} dropped (slow clients), {} HTTP requests",
               st.frames_sent, st.frames_dropped, st.http_requests);
  server_->stop();
}

}  // namespace hexapod::console
