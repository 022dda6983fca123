#include "hexapod/telemetry/raw_type.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace hexapod::telemetry {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

RawPubSubType::RawPubSubType(const std::string& type_name, bool keyed, std::uint32_t max_size) {
  setName(type_name.c_str());
  m_typeSize = max_size < 64 ? 64 : max_size;
  m_isGetKeyDefined = keyed;
  // No TypeObject/TypeInformation: the type is opaque here.
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawPubSubType::serialize(void* data, SerializedPayload_t* payload) {
  const auto* s = static_cast<const RawSample*>(data);
  if (s->bytes.size() < 4 || s->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
  payload->length = static_cast<std::uint32_t>(s->bytes.size());
  payload->encapsulation = (s->bytes[1] & 1u) ? CDR_LE : CDR_BE;
  return true;
}

bool RawPubSubType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RawSample*>(data);
  s->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<std::uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  return
      [data]() { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawPubSubType::createData() { return new RawSample(); }

void RawPubSubType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawPubSubType::getKey(void*, InstanceHandle_t* handle, bool) {
  if (!m_isGetKeyDefined) return false;
  *handle = InstanceHandle_t();
  handle->value[15] = 1;  // a valid (non-nil), constant handle
  return true;
}

std::string guidBytes(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::string s(16, '\0');
  std::memcpy(s.data(), guid.guidPrefix.value, 12);
  std::memcpy(s.data() + 12, guid.entityId.value, 4);
  return s;
}

std::int64_t toNs(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1000000000LL +
         static_cast<std::int64_t>(t.nanosec());
}

bool guidIsKeyedWriter(const std::string& g) {
  if (g.size() != 16) return false;
  const auto kind = static_cast<unsigned char>(g[15]);
  return kind == 0x02 || kind == 0xC2;
}

}  // namespace hexapod::telemetry
