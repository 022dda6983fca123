#include "client.hpp"

#include "hexapod/dds/launcher.hpp"

#include <cstdlib>
#include <filesystem>
#include <thread>

namespace hexapod::ctl {

namespace {
// Keeps a queue from growing without bound when nobody takes from it (status at 20 Hz).
template <class T>
void pushBounded(std::deque<T>& q, const T& v, std::size_t max = 4096) {
  q.push_back(v);
  if (q.size() > max) q.pop_front();
}
}  // namespace

std::string defaultProfile() {
  namespace fs = std::filesystem;
  if (!std::getenv("HEXAPOD_DEPLOY_DIR")) {
    // build*/bin/hexapodctl -> <repo>/deploy
    const fs::path p =
        fs::path(dds::executableDir()) / ".." / ".." / "deploy" / "qos" / "single_host.xml";
    std::error_code ec;
    if (fs::exists(p, ec)) return fs::weakly_canonical(p, ec).string();
  }
  return dds::defaultDeployDir() + "/qos/single_host.xml";
}

namespace {
dds::NodeOptions clientNode(int domain, const std::string& profile_file,
                            std::optional<security::IdentityFiles> security) {
  dds::NodeOptions n{domain, profile_file, "hexapod.participant", "hexapodctl", 0};
  n.security = std::move(security);
  return n;
}
}  // namespace

Client::Client(int domain, const std::string& profile_file, std::string sender,
               std::optional<security::IdentityFiles> security, Endpoints endpoints)
    : sender_(std::move(sender)),
      owned_node_(
          std::make_unique<dds::Node>(clientNode(domain, profile_file, std::move(security)))),
      node_(*owned_node_) {
  if (endpoints == Endpoints::Tcs) createEndpoints();
}

Client::Client(dds::Node& node, std::string sender) : sender_(std::move(sender)), node_(node) {
  createEndpoints();
}

void Client::createEndpoints() {
  cmd_out_ = node_.writer<msg::HexapodCommand>(dds::topic::kHexapodCommand, dds::qos::kCommand);
  track_out_ = node_.writer<msg::TrackTarget>(dds::topic::kTrackTarget, dds::qos::kCommand);
  ack_in_ =
      node_.reader<msg::CommandAck>(dds::topic::kCommandAck, dds::qos::kCommand,
                                    [this](const msg::CommandAck& a, const dds::fdds::SampleInfo&) {
                                      if (a.sender().to_string() != sender_)
                                        return;  // someone else's
                                      std::lock_guard<std::mutex> l(m_);
                                      pushBounded(acks_, a);
                                      cv_.notify_all();
                                    });
  status_in_ = node_.reader<msg::HexapodStatus>(
      dds::topic::kHexapodStatus, dds::qos::kStatus,
      [this](const msg::HexapodStatus& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> l(m_);
        pushBounded(statuses_, s);
        cv_.notify_all();
      });
  event_in_ = node_.reader<msg::HexapodEvent>(
      dds::topic::kHexapodEvent, dds::qos::kEvent,
      [this](const msg::HexapodEvent& e, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> l(m_);
        pushBounded(events_, e);
        cv_.notify_all();
      });
}

bool Client::waitPlanner(std::chrono::steady_clock::time_point deadline) {
  while (cmd_out_->matched() == 0 || ack_in_->matched() == 0) {
    if (std::chrono::steady_clock::now() > deadline || interrupted()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Matching is reported per side: our writer knowing the planner's reader does not mean its
  // reader knows our writer yet (a volatile reader drops what came before), nor that the
  // planner's ack writer knows our reader. The other side's endpoint announcements arrive
  // within a few ms on one host; wait that out rather than lose the command or its ack.
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  return true;
}

bool Client::waitTrackReader(std::chrono::steady_clock::time_point deadline) {
  while (track_out_->matched() == 0) {
    if (std::chrono::steady_clock::now() > deadline || interrupted()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::uint64_t Client::send(msg::HexapodCommand& c) {
  // Wall-clock ns: unique per sender across invocations too (a fixed --sender like "tcs"
  // would otherwise reuse id 1 every run).
  static std::uint64_t last = 0;
  std::uint64_t id = dds::wallNs();
  if (id <= last) id = last + 1;
  last = id;
  c.command_id(id);
  c.sender(sender_);
  if (c.send_time_ns() == 0) c.send_time_ns(dds::wallNs());
  if (!cmd_out_->write(c)) throw dds::DdsError("HexapodCommand write failed");
  return id;
}

Client::FaultResult Client::sendFault(msg::SimFault& f,
                                      std::chrono::steady_clock::time_point deadline) {
  namespace fdds = dds::fdds;
  fdds::DomainParticipant* p = node_.participant();
  fdds::TypeSupport ts(new dds::TypeSupportOf<msg::SimFault>::type());
  if (ts.register_type(p) != ReturnCode_t::RETCODE_OK && p->find_type(ts.get_type_name()).empty())
    throw dds::DdsError("cannot register type " + ts.get_type_name());
  fdds::Topic* topic =
      p->create_topic(dds::topic::kSimFault, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw dds::DdsError(std::string("cannot create topic ") + dds::topic::kSimFault);
  fault_pub_ = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (!fault_pub_) throw dds::DdsError("cannot create a publisher for SimFault");
  fault_out_ = std::make_unique<dds::Writer<msg::SimFault>>(
      fault_pub_, topic, std::string(dds::qos::kCommand) + ".writer");
  while (fault_out_->matched() == 0) {
    if (std::chrono::steady_clock::now() > deadline || interrupted()) return FaultResult::NoReader;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // The simulator's reader learns of our writer a little later than we of it (see waitPlanner);
  // a volatile reader would drop a sample sent before.
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  if (!fault_out_->write(f)) throw dds::DdsError("SimFault write failed");
  const auto left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now());
  const double s = std::max(left.count(), 0.1);
  const auto sec = static_cast<std::int32_t>(s);
  const eprosima::fastrtps::Duration_t wait(sec, static_cast<std::uint32_t>((s - sec) * 1e9));
  return fault_pub_->wait_for_acknowledgments(wait) == ReturnCode_t::RETCODE_OK
             ? FaultResult::Delivered
             : FaultResult::NotAcknowledged;
}

void Client::sendTelescope(msg::TelescopeState& s) {
  if (!telescope_out_)
    telescope_out_ =
        node_.writer<msg::TelescopeState>(dds::topic::kTelescopeState, dds::qos::kTelescope);
  if (!telescope_out_->write(s)) throw dds::DdsError("TelescopeState write failed");
}

std::size_t Client::telescopeReaders() {
  if (!telescope_out_)
    telescope_out_ =
        node_.writer<msg::TelescopeState>(dds::topic::kTelescopeState, dds::qos::kTelescope);
  return static_cast<std::size_t>(telescope_out_->matched());
}

std::optional<double> Client::simTime() {
  if (!sim_in_)
    sim_in_ = node_.reader<msg::SimSensorReadings>(
        dds::topic::kSimSensorReadings, dds::qos::kLoop,
        [this](const msg::SimSensorReadings& r, const dds::fdds::SampleInfo&) {
          const auto t = static_cast<std::int64_t>(r.sim_time_ns());
          // Newest only: a re-sent or reordered reading never moves the clock back.
          std::int64_t seen = sim_time_ns_.load();
          while (t > seen && !sim_time_ns_.compare_exchange_weak(seen, t)) {
          }
        });
  const std::int64_t t = sim_time_ns_.load();
  if (t < 0) return std::nullopt;
  return static_cast<double>(t) * 1e-9;
}

void Client::sendTrack(msg::TrackTarget& t) {
  t.sender(sender_);
  if (!track_out_->write(t)) throw dds::DdsError("TrackTarget write failed");
}

std::optional<msg::CommandAck> Client::nextAck(std::uint64_t id,
                                               std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> l(m_);
  std::optional<msg::CommandAck> out;
  cv_.wait_until(l, deadline, [&] {
    for (auto it = acks_.begin(); it != acks_.end(); ++it)
      if (it->command_id() == id) {
        out = *it;
        acks_.erase(it);
        return true;
      }
    return interrupted_;
  });
  return out;
}

std::optional<msg::HexapodStatus> Client::latestStatus(
    std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> l(m_);
  if (!cv_.wait_until(l, deadline, [&] { return !statuses_.empty() || interrupted_; }) ||
      statuses_.empty())
    return std::nullopt;
  msg::HexapodStatus s = statuses_.back();
  statuses_.clear();
  return s;
}

std::optional<msg::HexapodStatus> Client::nextStatus(
    std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> l(m_);
  if (!cv_.wait_until(l, deadline, [&] { return !statuses_.empty() || interrupted_; }) ||
      statuses_.empty())
    return std::nullopt;
  msg::HexapodStatus s = statuses_.front();
  statuses_.pop_front();
  return s;
}

std::deque<msg::HexapodEvent> Client::takeEvents() {
  std::lock_guard<std::mutex> l(m_);
  std::deque<msg::HexapodEvent> out;
  out.swap(events_);
  return out;
}

void Client::interrupt() {
  std::lock_guard<std::mutex> l(m_);
  interrupted_ = true;
  cv_.notify_all();
}

bool Client::interrupted() const {
  std::lock_guard<std::mutex> l(m_);
  return interrupted_;
}

}  // namespace hexapod::ctl
