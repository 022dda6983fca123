#pragma once
// Who wrote a sample, by certificate: the subjects of a secure participant's remote
// participants, learnt from discovery (the identity token's "dds.cert.sn", which PKI-DH fills
// from the authenticated certificate), looked up by the writer GUID of a SampleInfo. For issue
// 15 item 4: the planner's ack and log name this, not the self-declared HexapodCommand.sender.
#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <map>
#include <mutex>
#include <string>

namespace hexapod::dds {

class PeerIdentities : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  /// Becomes `participant`'s listener, for participant discovery only (mask none: the readers'
  /// own listeners keep their data). Create it right after the participant, before any reader:
  /// a participant discovered earlier is not known. The participant must outlive nothing: the
  /// destructor removes the listener.
  explicit PeerIdentities(eprosima::fastdds::dds::DomainParticipant* participant);
  /// Not attached: to be given to create_participant as its listener (mask none), so that no
  /// participant is discovered before it listens (what dds::Node does).
  PeerIdentities() = default;
  ~PeerIdentities() override;
  PeerIdentities(const PeerIdentities&) = delete;
  PeerIdentities& operator=(const PeerIdentities&) = delete;

  /// The certificate subject of the participant owning `writer`, in the RFC 2253 form of the
  /// permissions' subject_name ("CN=tcs,O=hexapod"); empty when unknown (plain DDS, not
  /// discovered, or gone).
  std::string subjectOf(const eprosima::fastrtps::rtps::GUID_t& writer) const;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> subjects_;
};

}  // namespace hexapod::dds
