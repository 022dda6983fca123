// The state estimator's trust decision without DDS: valid poses with the crossed layout, and
// the refusals: a bad channel, the paper's `similar` layout at home (singular: no trusted
// pose, so the controller cannot enable there), a residual above the limit, an uncertainty
// above the required accuracy.
#include "hexapod/control/decoupled.hpp"
#include "hexapod/control/estimator.hpp"
#include "hexapod/kinematics/example_geometry.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/kinematics/statics.hpp"
#include "hexapod/plant/example.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace hexapod;
using namespace hexapod::control;

namespace {

Pose home() {
  Pose p;
  p.position = examples::homePosition();
  return p;
}

EstimatorParams params(const SensorGeometry& g) {
  EstimatorParams p;
  p.sensors = g;
  p.workspace.home = home();
  p.sensor_noise = 5e-9;
  p.max_residual = 1e-6;
  p.max_condition = 50;
  p.max_position_uncertainty = 1e-6;
  return p;
}

const std::array<int, 6> kAllOk{};

Pose offHome() {
  return retract(home(), (Vector6d() << 0.01, -0.02, 0.005, 0.002, -0.001, 0.003).finished());
}

}  // namespace

TEST_CASE("estimator: the crossed layout gives a trusted pose, global then tracked",
          "[control][estimator]") {
  const auto g = examples::generalSensors();
  PoseEstimator e(params(g));
  const Pose truth = offHome();
  const Vector6d L = legLengths(g.legs, truth);
  auto r = e.estimate(L, kAllOk);
  INFO(r.reason);
  REQUIRE(r.valid);
  CHECK(r.source == EstimateSource::Global);
  CHECK(difference(r.pose, truth).norm() < 1e-9);
  CHECK(std::string(r.reason).empty());
  CHECK(r.condition > 1);
  CHECK(r.condition < 50);
  r = e.estimate(L, kAllOk);
  CHECK(r.valid);
  CHECK(r.source == EstimateSource::Tracked);
}

TEST_CASE("estimator: a bad channel is never a valid pose, and keeps the prior",
          "[control][estimator]") {
  const auto g = examples::generalSensors();
  PoseEstimator e(params(g));
  const Vector6d L = legLengths(g.legs, offHome());
  REQUIRE(e.estimate(L, kAllOk).valid);
  std::array<int, 6> status{};
  status[3] = 2;  // rate exceeded
  const auto& r = e.estimate(L, status);
  CHECK_FALSE(r.valid);
  CHECK(r.source == EstimateSource::None);
  CHECK_THAT(std::string(r.reason), Catch::Contains("channel 4"));
  CHECK(e.hasPrior());
  CHECK(e.estimate(L, kAllOk).source == EstimateSource::Tracked);
}

TEST_CASE("estimator: lengths no pose fits are refused and drop the prior",
          "[control][estimator]") {
  const auto g = examples::generalSensors();
  PoseEstimator e(params(g));
  REQUIRE(e.estimate(legLengths(g.legs, offHome()), kAllOk).valid);
  REQUIRE(e.hasPrior());
  // 5 cm sensors: the platform joints cannot come that close to the base joints.
  const auto& r = e.estimate(Vector6d::Constant(0.05), kAllOk);
  INFO(r.reason);
  CHECK_FALSE(r.valid);
  CHECK_FALSE(std::string(r.reason).empty());
  CHECK_FALSE(e.hasPrior());  // the next sample starts from a global solve
}

TEST_CASE(
    "estimator: the paper's similar layout at home is not trusted; the law refuses to enable on it",
    "[control][estimator][fault]") {
  const auto g = examples::similarSensors();
  PoseEstimator e(params(g));
  const Vector6d L = legLengths(g.legs, home());
  const PoseEstimate r = e.estimate(L, kAllOk);
  INFO(r.reason);
  CHECK_FALSE(r.valid);
  const std::string why = r.reason;
  CHECK((why.find("ill-conditioned") != std::string::npos ||
         why.find("uncertainty") != std::string::npos ||
         why.find("forward kinematics") != std::string::npos));

  // The controller given that estimate: enable() is accepted (Disabled -> Enabled), but the
  // first cycle on an untrusted pose enters the safe state and commands no motion.
  DecoupledParams dp;
  dp.sensors = g.legs;
  dp.actuators = plant::example::actuators();
  dp.payload = plant::example::payload();
  dp.gravity = gravityAtElevation(M_PI / 2);
  dp.pid = pidFromBandwidth(100.0, 20.0, 10.0);
  dp.inertia_weighting = true;
  DecoupledController law(dp);
  REQUIRE(law.enable());
  DecoupledInput in;
  in.now = in.sensor_time = in.setpoint_time = 0.001;
  in.sensors_ok = true;
  in.pose = r.source == EstimateSource::None ? home() : r.pose;
  in.pose_valid = r.valid;
  in.measured_lengths = L;
  in.desired_lengths = L;
  const ActuatorCommand c = law.update(in);
  CHECK(c.mode == ActuatorMode::Brake);
  CHECK(law.state() == ControllerState::Fault);
  CHECK(law.fault() == FaultCode::InvalidPose);

  // The crossed layout at the same pose, same limits: trusted.
  const auto gc = examples::generalSensors();
  PoseEstimator ec(params(gc));
  const auto rc = ec.estimate(legLengths(gc.legs, home()), kAllOk);
  INFO(rc.reason);
  CHECK(rc.valid);
}

TEST_CASE("estimator: a required accuracy the layout cannot meet is refused",
          "[control][estimator]") {
  const auto g = examples::generalSensors();
  EstimatorParams p = params(g);
  p.sensor_noise = 1e-6;              // a coarse sensor
  p.max_position_uncertainty = 1e-7;  // asked for 0.1 um
  PoseEstimator e(p);
  const auto& r = e.estimate(legLengths(g.legs, offHome()), kAllOk);
  CHECK_FALSE(r.valid);
  CHECK_THAT(std::string(r.reason), Catch::Contains("uncertainty"));
  EstimatorParams q = params(g);
  q.max_condition = 1;
  CHECK_THROWS_WITH(PoseEstimator(q), Catch::Contains("max_condition"));
}
