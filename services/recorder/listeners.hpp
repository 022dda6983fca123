#pragma once
// The recorder's participant listener: writer discovery, on a Fast DDS thread (listeners.cpp).
// Its definition is here because recorder.cpp owns it (creates and deletes it).
#include "recorder.hpp"

namespace hexapod::recorder {

class Recorder::ParticipantListener : public fdds::DomainParticipantListener {
 public:
  explicit ParticipantListener(Recorder& r) : r_(r) {}
  void on_publisher_discovery(fdds::DomainParticipant* p,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  Recorder& r_;
};

}  // namespace hexapod::recorder
