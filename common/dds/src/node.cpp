#include "hexapod/dds/node.hpp"

#include "hexapod/dds/clock.hpp"

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <spdlog/spdlog.h>

#include <ctime>
#include <filesystem>

namespace hexapod::dds {

std::uint64_t wallNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

void loadProfiles(const std::string& file) {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  if (file.empty()) throw DdsError("no Fast DDS XML profiles file given");
  if (!std::filesystem::is_regular_file(file))
    throw DdsError("Fast DDS XML profiles file not found: " + file);
  // A malformed file only logs "XMLPARSER Error" and keeps the defaults: fail loudly instead.
  const auto rc = fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file);
  if (rc != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load Fast DDS XML profiles file " + file +
                   " (malformed XML or schema error)");
}

std::string addSecurity(fdds::DomainParticipantQos& pqos, const NodeOptions& options) {
  if (!options.security) return {};
  const security::IdentityFiles& f = *options.security;
  for (const auto& p : pqos.properties().properties())
    if (p.name().rfind("dds.sec.", 0) == 0)
      throw DdsError("participant profile '" + options.participant_profile + "' in " +
                     options.profile_file + " already sets DDS-Security property " + p.name() +
                     ": give the identity either there or by NodeOptions, not both");
  // Fast DDS refuses a bad identity only by failing the participant, silently at its default
  // log level: check first and name the file.
  try {
    security::checkIdentity(f);
    for (const auto& [name, value] : security::participantProperties(f))
      pqos.properties().properties().emplace_back(name, value);
    return security::certificateSubject(f.certificate);
  } catch (const security::SecurityError& e) {
    throw DdsError(std::string("DDS-Security identity refused: ") + e.what());
  }
}

Node::Node(const NodeOptions& options) : options_(options) {
  if (options_.domain_id < 0 || options_.domain_id > 232)
    throw DdsError("DDS domain id " + std::to_string(options_.domain_id) + " outside 0..232");
  loadProfiles(options_.profile_file);
  if (!pinCallingThread(options_.cpus)) {
    spdlog::warn("cannot run on CPUs {} (not on this machine?): running on any CPU, no idle poll",
                 formatCpuList(options_.cpus));
    options_.cpus.clear();
  }
  if (options_.idle_poll && !options_.cpus.empty()) {
    idle_poller_ = std::make_unique<IdlePoller>(options_.cpus);
    spdlog::info("idle poll on CPU {}", formatCpuList(options_.cpus));
  }
  if (options_.realtime_priority > 0 &&
      !PeriodicClock::tryRealtimePriority(options_.realtime_priority))
    spdlog::warn("cannot set SCHED_FIFO priority {} (no CAP_SYS_NICE?): normal scheduling",
                 options_.realtime_priority);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, pqos) !=
      ReturnCode_t::RETCODE_OK)
    throw DdsError("participant profile '" + options_.participant_profile + "' not found in " +
                   options_.profile_file);
  if (!options_.name.empty()) pqos.name(options_.name);
  if (options_.security) {
    subject_ = addSecurity(pqos, options_);
    peers_ = std::make_unique<PeerIdentities>();
  }
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id),
                                             pqos, peers_.get(), fdds::StatusMask::none());
  if (!participant_) {
    if (options_.security)
      throw DdsError("cannot create DDS participant on domain " +
                     std::to_string(options_.domain_id) + " with DDS-Security identity " +
                     subject_ + " (" + options_.security->certificate +
                     "): Fast DDS refused it although its files passed the start-up check "
                     "(plugins missing from this Fast DDS build?)");
    throw DdsError("cannot create DDS participant on domain " + std::to_string(options_.domain_id));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create DDS publisher/subscriber");
  }
}

Node::~Node() {
  // Writers and readers are owned by the services and deleted before the node.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace hexapod::dds
