#include "fixtures.hpp"
#include "hexapod/kinematics/wrench.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;

namespace {
// Direct force and moment balance: each force along its leg, moment about the base origin
// taken at the BASE joint (another point on the same line of action than the upper joint).
Vector6d directWrench(const LegSet& legs, const Pose& pose, const Vector6d& f) {
  Vector6d w = Vector6d::Zero();
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d u = (pose.toBase(legs.platform[n]) - legs.base[n]).normalized();
    w.head<3>() += f(n) * u;
    w.tail<3>() += legs.base[n].cross(f(n) * u);
  }
  return w;
}
double relErr(const Vector6d& a, const Vector6d& b) {
  const double fs = std::max(b.head<3>().norm(), 1e-300), ms = std::max(b.tail<3>().norm(), 1e-300);
  return std::max((a.head<3>() - b.head<3>()).norm() / fs, (a.tail<3>() - b.tail<3>()).norm() / ms);
}
}  // namespace

TEST_CASE("actuator forces reproduce the virtual sensor wrench to 1e-9", "[kinematics][wrench]") {
  const LegSet act = examples::actuators();
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  for (const SensorGeometry& s : {examples::generalSensors(), examples::similarSensors()}) {
    for (int k = 0; k < 100; ++k) {
      const Pose p = test::randomPose(rng, 0.2, 0.17);
      Vector6d fv;
      for (int i = 0; i < 6; ++i) fv(i) = u(rng);
      Vector6d fa;
      REQUIRE(actuatorForcesFromVirtual(act, s.legs, p, fv, fa));
      const Vector6d want = directWrench(s.legs, p, fv);
      CHECK(relErr(directWrench(act, p, fa), want) < 1e-9);
      CHECK(relErr(wrenchFromLegForces(act, p, fa), want) < 1e-9);
    }
  }
}

TEST_CASE("the paper's r_s (leg vector) would lose the sensor moments", "[kinematics][wrench]") {
  // r_s = R A + P - B is parallel to u_s: r_s x u_s = 0 for every sensor (design point 5,
  // docs/kinematics.md).
  const LegSet s = examples::generalSensors().legs;
  const Pose p = test::exampleHome();
  Vector6d fv;
  fv << 100, -50, 300, 20, -70, 400;
  Eigen::Vector3d paper_moment = Eigen::Vector3d::Zero();
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d rs = p.toBase(s.platform[n]) - s.base[n];
    paper_moment += rs.cross(fv(n) * rs.normalized());
  }
  CHECK(paper_moment.norm() < 1e-9);
  CHECK(directWrench(s, p, fv).tail<3>().norm() > 1.0);
}

TEST_CASE("wrench mapping refuses a singular actuator set", "[kinematics][wrench]") {
  LegSet act = examples::actuators();
  for (int n = 0; n < 6; ++n)
    act.platform[n] = Eigen::Vector3d::Zero();  // all legs through one point
  Vector6d fa = Vector6d::Constant(7.0);
  CHECK_FALSE(actuatorForcesFromVirtual(act, examples::generalSensors().legs, test::exampleHome(),
                                        Vector6d::Ones(), fa));
  CHECK(fa(0) == 7.0);
  CHECK_FALSE(actuatorForcesFromVirtual(examples::actuators(), examples::generalSensors().legs,
                                        test::exampleHome(), Vector6d::Constant(std::nan("")), fa));
}
