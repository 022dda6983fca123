// The example geometry exists twice: deploy/geometry/example.pbtxt (what services load) and
// hexapod/kinematics/example_geometry.hpp (unit tests and benchmarks without a file). This
// keeps the two in step.
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/kinematics/example_geometry.hpp"

#include <catch2/catch.hpp>

namespace {

void requireSame(const hexapod::Points6& a, const hexapod::Points6& b) {
  for (int n = 0; n < 6; ++n) REQUIRE((a[n] - b[n]).norm() < 1e-9);
}

}  // namespace

TEST_CASE("deploy/geometry/example.pbtxt matches examples:: in code", "[config][example]") {
  const auto g = hexapod::loadGeometry(HEXAPOD_SOURCE_DIR "/deploy/geometry/example.pbtxt");
  const auto actuators = hexapod::examples::actuators();
  const auto sensors = hexapod::examples::generalSensors();
  requireSame(g.actuators.base, actuators.base);
  requireSame(g.actuators.platform, actuators.platform);
  REQUIRE(g.sensors.layout == hexapod::SensorLayout::General);
  requireSame(g.sensors.legs.base, sensors.legs.base);
  requireSame(g.sensors.legs.platform, sensors.legs.platform);
  REQUIRE((g.home.position - hexapod::examples::homePosition()).norm() < 1e-12);
  REQUIRE((g.pivot - hexapod::examples::pivot()).norm() < 1e-12);
}
