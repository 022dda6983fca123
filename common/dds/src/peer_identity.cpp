#include "hexapod/dds/peer_identity.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>

namespace hexapod::dds {
namespace {

// PKI-DH's "/O=site/CN=name" (OpenSSL's one-line form) in the RFC 2253 form the permissions'
// subject_name uses, "CN=name,O=site": components reversed, joined by ','. Exact for the plain
// names tools/hexapod-pki issues; a value holding '/' or ',' would need OpenSSL's escaping.
std::string rfc2253(const std::string& oneline) {
  if (oneline.empty() || oneline.front() != '/') return oneline;
  std::string out;
  std::size_t end = oneline.size();
  while (end > 0) {
    const std::size_t start = oneline.rfind('/', end - 1);
    if (!out.empty()) out += ',';
    out += oneline.substr(start + 1, end - start - 1);
    end = start;
  }
  return out;
}

}  // namespace

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

PeerIdentities::PeerIdentities(fdds::DomainParticipant* participant) : participant_(participant) {
  participant_->set_listener(this, fdds::StatusMask::none());
}

PeerIdentities::~PeerIdentities() {
  if (participant_) participant_->set_listener(nullptr);
}

std::string PeerIdentities::subjectOf(const rtps::GUID_t& writer) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = subjects_.find(writer.guidPrefix);
  return it == subjects_.end() ? std::string() : it->second;
}

void PeerIdentities::on_participant_discovery(fdds::DomainParticipant*,
                                              rtps::ParticipantDiscoveryInfo&& info) {
  const rtps::GuidPrefix_t prefix = info.info.m_guid.guidPrefix;
  std::lock_guard<std::mutex> lock(mutex_);
  switch (info.status) {
    case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
    case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: {
#if HAVE_SECURITY
      for (const auto& p : info.info.identity_token_.properties())
        if (p.name() == "dds.cert.sn") subjects_[prefix] = rfc2253(p.value());
#endif
      break;
    }
    default:
      subjects_.erase(prefix);
  }
}

}  // namespace hexapod::dds
