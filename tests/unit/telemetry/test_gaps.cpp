#include <catch2/catch.hpp>

#include "hexapod/telemetry/gaps.hpp"

using namespace hexapod::telemetry;

TEST_CASE("gap tracker reports jumps per writer", "[telemetry]") {
  GapTracker g;
  const std::string a(16, 'a'), b(16, 'b');
  CHECK(g.observe(a, 5).first);  // joining late is not a gap
  CHECK(g.observe(a, 6).missing == 0);
  const auto o = g.observe(a, 10);
  CHECK(o.missing_from == 7);
  CHECK(o.missing == 3);
  CHECK(g.observe(b, 1).first);
  CHECK(g.observe(b, 2).missing == 0);
  CHECK(g.observe(a, 10).out_of_order);
  CHECK(g.observe(a, 11).missing == 0);
  CHECK(g.totalGaps() == 1);
  CHECK(g.totalMissing() == 3);
  CHECK(g.writers().at(a).received == 5);
  CHECK(g.writers().at(a).out_of_order == 1);
  CHECK(g.writers().at(b).missing == 0);
}

TEST_CASE("guid text", "[telemetry]") {
  std::string guid(16, '\0');
  guid[0] = 0x01;
  guid[11] = static_cast<char>(0xAB);
  guid[15] = 0x03;
  CHECK(guidToString(guid) == "01.00.00.00.00.00.00.00.00.00.00.ab|0.0.0.3");
}
