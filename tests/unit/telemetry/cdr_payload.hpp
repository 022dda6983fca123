#pragma once
// The CDR bytes of a sample, as its static PubSubType serializes it (what a recording stores):
// shared by the tests that write recordings by hand.
#include <fastrtps/rtps/common/SerializedPayload.h>
#include <catch2/catch.hpp>

#include <string>

template <class PubSub, class T>
std::string payloadOf(T& x) {
  PubSub pst;
  eprosima::fastrtps::rtps::SerializedPayload_t p(pst.getSerializedSizeProvider(&x)());
  REQUIRE(pst.serialize(&x, &p));
  return std::string(reinterpret_cast<const char*>(p.data), p.length);
}
