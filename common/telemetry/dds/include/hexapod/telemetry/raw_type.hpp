#pragma once
// DDS side of the telemetry tools (target hexapod::telemetry_dds; hexapod::telemetry itself has
// no DDS): a TopicDataType that registers under any type name and carries the serialized sample
// unchanged (CDR bytes with their encapsulation header). The recorder subscribes with it to
// types it was not compiled with; hexapod-log replay publishes recorded payloads with it.
#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/Time_t.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace hexapod::telemetry {

struct RawSample {
  std::vector<std::uint8_t> bytes;  // encapsulation header (4 bytes) + CDR body
};

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // keyed: the topic kind of the writers it must match (WITH_KEY). max_size: largest sample
  // expected (a hint for Fast DDS's pools; larger samples still work).
  RawPubSubType(const std::string& type_name, bool keyed, std::uint32_t max_size);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  // The key fields are unknown without the type: every sample maps to one instance (the key hash
  // writers send inline, when present, is what Fast DDS uses instead).
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override;
};

// 16 bytes: GUID prefix then entity id.
std::string guidBytes(const eprosima::fastrtps::rtps::GUID_t& guid);
std::int64_t toNs(const eprosima::fastrtps::rtps::Time_t& t);
// Entity kind of the writer (last byte of the entity id): with key (0x02, 0xC2) or not.
bool guidIsKeyedWriter(const std::string& guid_bytes);

}  // namespace hexapod::telemetry
