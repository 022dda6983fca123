#include "hexapod/config/geometry_config.hpp"

#include "hexapod/config/geometry.pb.h"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/kinematics/validate.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

namespace hexapod {
namespace {

namespace pbc = hexapod::config;

std::string idx(const std::string& path, int i) { return path + "[" + std::to_string(i) + "]"; }

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

class Checker {
 public:
  explicit Checker(const TextProtoLocations& where) : where_(where) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    where_.fail(path, what);
  }
  void check(bool ok, const std::string& path, const std::string& what) const {
    where_.check(ok, path, what);
  }
  void require(bool present, const std::string& path) const {
    check(present, path, "missing (required)");
  }
  double finite(double v, const std::string& path) const {
    check(std::isfinite(v), path, "must be a finite number, got " + num(v));
    return v;
  }
  double positive(double v, const std::string& path) const {
    finite(v, path);
    check(v > 0, path, "must be > 0, got " + num(v));
    return v;
  }
  Eigen::Vector3d vec(const pbc::Vec3& v, const std::string& path) const {
    return {finite(v.x(), path + ".x"), finite(v.y(), path + ".y"), finite(v.z(), path + ".z")};
  }
  template <class Repeated>
  void count(const Repeated& r, int n, const std::string& path, const std::string& what) const {
    check(r.size() == n, path,
          "needs exactly " + std::to_string(n) + " " + what + ", got " + std::to_string(r.size()));
  }

 private:
  const TextProtoLocations& where_;
};

Points6 points(const Checker& c, const google::protobuf::RepeatedPtrField<pbc::Vec3>& r,
               const std::string& path, const std::string& what) {
  c.count(r, 6, path, what);
  Points6 p;
  for (int n = 0; n < 6; ++n) p[n] = c.vec(r.Get(n), idx(path, n));
  return p;
}

// Mounting axes: given (6 entries, normalised) or the leg directions at home.
JointAxes axes(const Checker& c, const google::protobuf::RepeatedPtrField<pbc::Vec3>& base,
               const google::protobuf::RepeatedPtrField<pbc::Vec3>& platform,
               const std::string& path, const LegSet& legs, const Pose& home) {
  const Eigen::Matrix<double, 3, 6> u = legDirections(legs, home);
  const Eigen::Matrix3d R = home.R();
  JointAxes a;
  for (int n = 0; n < 6; ++n) {
    a.base[n] = u.col(n);
    a.platform[n] = R.transpose() * u.col(n);
  }
  auto read = [&](const google::protobuf::RepeatedPtrField<pbc::Vec3>& r, const std::string& p,
                  Points6& out) {
    if (r.empty()) return;
    c.count(r, 6, p, "axes (or none)");
    for (int n = 0; n < 6; ++n) {
      const Eigen::Vector3d v = c.vec(r.Get(n), idx(p, n));
      c.check(v.norm() > 1e-9, idx(p, n), "a mounting axis must not be the zero vector");
      out[n] = v.normalized();
    }
  };
  read(base, path + ".base_joint_axes", a.base);
  read(platform, path + ".platform_joint_axes", a.platform);
  return a;
}

LegLimits legLimits(const Checker& c, const pbc::LegLimits& m, const std::string& path) {
  LegLimits l;
  c.require(m.has_min_length_m(), path + ".min_length_m");
  c.require(m.has_max_length_m(), path + ".max_length_m");
  l.min_length = c.positive(m.min_length_m(), path + ".min_length_m");
  l.max_length = c.positive(m.max_length_m(), path + ".max_length_m");
  c.check(l.min_length < l.max_length, path + ".max_length_m",
          "must be > min_length_m (" + num(l.min_length) + "), got " + num(l.max_length));
  auto angle = [&](bool has, double v, const std::string& p) {
    c.require(has, p);
    c.finite(v, p);
    c.check(v > 0 && v < M_PI, p, "must be in (0, pi) rad, got " + num(v));
    return v;
  };
  l.max_base_joint_angle = angle(m.has_base_joint_max_angle_rad(), m.base_joint_max_angle_rad(),
                                 path + ".base_joint_max_angle_rad");
  l.max_platform_joint_angle =
      angle(m.has_platform_joint_max_angle_rad(), m.platform_joint_max_angle_rad(),
            path + ".platform_joint_max_angle_rad");
  c.require(m.has_leg_diameter_m(), path + ".leg_diameter_m");
  l.leg_diameter = c.positive(m.leg_diameter_m(), path + ".leg_diameter_m");
  return l;
}

void checkHomeLengths(const Checker& c, const LegSet& legs, const Pose& home, const LegLimits& l,
                      const std::string& limits_path, const std::string& what) {
  const Vector6d len = legLengths(legs, home);
  for (int n = 0; n < 6; ++n) {
    if (len(n) < l.min_length) {
      c.fail(limits_path + ".min_length_m",
             what + " leg " + std::to_string(n + 1) + " is " + num(len(n)) +
                 " m long at home, below min_length_m " + num(l.min_length));
    }
    if (len(n) > l.max_length) {
      c.fail(limits_path + ".max_length_m",
             what + " leg " + std::to_string(n + 1) + " is " + num(len(n)) +
                 " m long at home, above max_length_m " + num(l.max_length));
    }
  }
}

Pose pose(const Checker& c, const pbc::Pose& m, const std::string& path) {
  Pose p;
  p.position = c.vec(m.position_m(), path + ".position_m");
  if (m.has_quaternion()) {
    const auto& q = m.quaternion();
    const std::string qp = path + ".quaternion";
    Eigen::Quaterniond qq(c.finite(q.w(), qp + ".w"), c.finite(q.x(), qp + ".x"),
                          c.finite(q.y(), qp + ".y"), c.finite(q.z(), qp + ".z"));
    c.check(std::abs(qq.norm() - 1.0) < 1e-6, qp,
            "must be a unit quaternion (w, x, y, z), its norm is " + num(qq.norm()));
    p.rotation = qq.normalized();
  } else if (m.has_fixed_axes()) {
    const auto& r = m.fixed_axes();
    const std::string rp = path + ".fixed_axes";
    p.rotation =
        fromFixedXYZ({c.finite(r.rx_rad(), rp + ".rx_rad"), c.finite(r.ry_rad(), rp + ".ry_rad"),
                      c.finite(r.rz_rad(), rp + ".rz_rad")});
  }
  return p.canonical();
}

}  // namespace

HexapodGeometry geometryFromMessage(const pbc::HexapodGeometry& m,
                                    const TextProtoLocations& where) {
  const Checker c(where);
  HexapodGeometry g;
  g.name = m.name();
  g.description = m.description();
  g.source = where.path();

  // Home first: default joint axes depend on it.
  c.require(m.has_home(), "home");
  g.home = pose(c, m.home(), "home");
  g.pivot = c.vec(m.pivot_m(), "pivot_m");

  c.require(m.has_actuators(), "actuators");
  g.actuators.base = points(c, m.actuators().base_joints(), "actuators.base_joints", "base joints");
  g.actuators.platform =
      points(c, m.actuators().platform_joints(), "actuators.platform_joints", "platform joints");
  try {
    checkLegSet(g.actuators, "actuators");
  } catch (const GeometryError& e) {
    c.fail("actuators", e.what());
  }
  {
    const double cond = conditionNumber(lengthJacobian(g.actuators, g.home));
    c.check(std::isfinite(cond) && cond < 1e6, "actuators",
            "the actuator Jacobian is singular at home (condition number " + num(cond) + ")");
  }
  g.actuator_axes = axes(c, m.actuators().base_joint_axes(), m.actuators().platform_joint_axes(),
                         "actuators", g.actuators, g.home);

  c.require(m.has_sensors(), "sensors");
  if (m.sensors().has_similar()) {
    const auto& s = m.sensors().similar();
    const std::string sp = "sensors.similar";
    c.require(s.has_mu(), sp + ".mu");
    const double mu = c.positive(s.mu(), sp + ".mu");
    c.check(std::abs(mu - 1.0) > 1e-3, sp + ".mu",
            "mu ~ 1 makes the sensors parallel and the layout singular, got " + num(mu));
    c.count(s.base_joints(), 6, sp + ".base_joints", "base joints");
    std::array<Eigen::Vector2d, 6> xy;
    for (int n = 0; n < 6; ++n) {
      const std::string jp = idx(sp + ".base_joints", n);
      xy[n] = {c.finite(s.base_joints(n).x(), jp + ".x"),
               c.finite(s.base_joints(n).y(), jp + ".y")};
    }
    g.sensors = makeSimilarGeometry(mu, xy);
    g.sensor_axes = axes(c, {}, {}, sp, g.sensors.legs, g.home);
  } else if (m.sensors().has_general()) {
    const auto& s = m.sensors().general();
    const std::string sp = "sensors.general";
    LegSet legs;
    legs.base = points(c, s.base_joints(), sp + ".base_joints", "base joints");
    legs.platform = points(c, s.platform_joints(), sp + ".platform_joints", "platform joints");
    g.sensors = makeGeneralGeometry(legs);
    g.sensor_axes = axes(c, s.base_joint_axes(), s.platform_joint_axes(), sp, legs, g.home);
  } else {
    c.fail("sensors", "needs a layout: 'similar { ... }' or 'general { ... }'");
  }
  // The kinematics library's checks: coincident joints; for 'similar' also mu and cond(Q)
  // (six base joints on one conic make the closed form singular).
  try {
    checkLegSet(g.sensors.legs, "sensors");
    validateSensorGeometry(g.sensors);
  } catch (const GeometryError& e) {
    c.fail(m.sensors().has_similar() ? "sensors.similar.base_joints" : "sensors.general", e.what());
  }

  c.require(m.has_payload(), "payload");
  c.require(m.payload().has_mass_kg(), "payload.mass_kg");
  g.payload.mass = c.positive(m.payload().mass_kg(), "payload.mass_kg");
  g.payload.com_platform = c.vec(m.payload().com_m(), "payload.com_m");
  {
    const auto& in = m.payload().inertia_kg_m2();
    const std::string ip = "payload.inertia_kg_m2";
    Eigen::Matrix3d I;
    I << c.finite(in.xx(), ip + ".xx"), c.finite(in.xy(), ip + ".xy"),
        c.finite(in.xz(), ip + ".xz"), in.xy(), c.finite(in.yy(), ip + ".yy"),
        c.finite(in.yz(), ip + ".yz"), in.xz(), in.yz(), c.finite(in.zz(), ip + ".zz");
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    const double tol = 1e-9 * std::max(1.0, ev.cwiseAbs().maxCoeff());
    c.check(ev.minCoeff() >= -tol, ip,
            "must be positive semi-definite, smallest principal moment " + num(ev.minCoeff()));
    c.check(ev(2) <= ev(0) + ev(1) + tol, ip,
            "principal moments violate the triangle inequality (" + num(ev(0)) + ", " + num(ev(1)) +
                ", " + num(ev(2)) + ")");
    g.payload.inertia_com = I;
  }

  c.require(m.has_limits(), "limits");
  c.require(m.limits().has_actuators(), "limits.actuators");
  c.require(m.limits().has_sensors(), "limits.sensors");
  g.limits.actuators = legLimits(c, m.limits().actuators(), "limits.actuators");
  g.limits.sensors = legLimits(c, m.limits().sensors(), "limits.sensors");
  checkHomeLengths(c, g.actuators, g.home, g.limits.actuators, "limits.actuators", "actuator");
  checkHomeLengths(c, g.sensors.legs, g.home, g.limits.sensors, "limits.sensors", "sensor");

  c.require(m.has_workspace(), "workspace");
  g.workspace.home = g.home;
  {
    const std::string wp = "workspace.translation_half_range_m";
    c.require(m.workspace().has_translation_half_range_m(), wp);
    const auto& h = m.workspace().translation_half_range_m();
    g.workspace.translation_half_range = {
        c.positive(h.x(), wp + ".x"), c.positive(h.y(), wp + ".y"), c.positive(h.z(), wp + ".z")};
    const std::string rp = "workspace.max_rotation_rad";
    c.require(m.workspace().has_max_rotation_rad(), rp);
    g.workspace.max_rotation = c.positive(m.workspace().max_rotation_rad(), rp);
    c.check(g.workspace.max_rotation < M_PI, rp,
            "must be < pi rad, got " + num(g.workspace.max_rotation));
  }

  c.require(m.has_stiffness(), "stiffness");
  c.require(m.stiffness().has_actuator_axial_n_per_m(), "stiffness.actuator_axial_n_per_m");
  g.actuator_axial_stiffness =
      c.positive(m.stiffness().actuator_axial_n_per_m(), "stiffness.actuator_axial_n_per_m");
  if (m.stiffness().has_sensor_axial_n_per_m()) {
    g.sensor_axial_stiffness =
        c.positive(m.stiffness().sensor_axial_n_per_m(), "stiffness.sensor_axial_n_per_m");
  }

  c.require(m.has_sensor_noise_m(), "sensor_noise_m");
  g.sensor_noise = c.finite(m.sensor_noise_m(), "sensor_noise_m");
  c.check(g.sensor_noise >= 0, "sensor_noise_m", "must be >= 0, got " + num(g.sensor_noise));

  if (m.has_thermal()) {
    const auto& t = m.thermal();
    c.require(t.has_reference_temperature_k(), "thermal.reference_temperature_k");
    g.thermal.reference_temperature =
        c.positive(t.reference_temperature_k(), "thermal.reference_temperature_k");
    auto coefficient = [&](double a, const std::string& f) {
      c.finite(a, "thermal." + f);
      c.check(std::abs(a) < 1e-3, "thermal." + f, "must be within +-1e-3 1/K, got " + num(a));
      return a;
    };
    g.thermal.actuator_expansion =
        coefficient(t.actuator_expansion_per_k(), "actuator_expansion_per_k");
    g.thermal.structure_expansion =
        coefficient(t.structure_expansion_per_k(), "structure_expansion_per_k");
    g.thermal.sensor_mount_expansion =
        coefficient(t.sensor_mount_expansion_per_k(), "sensor_mount_expansion_per_k");
    g.thermal.sensor_bar_expansion =
        coefficient(t.sensor_bar_expansion_per_k(), "sensor_bar_expansion_per_k");
    g.thermal.temperature_error = c.finite(t.temperature_error_k(), "thermal.temperature_error_k");
    c.check(g.thermal.temperature_error >= 0, "thermal.temperature_error_k",
            "must be >= 0, got " + num(g.thermal.temperature_error));
  }
  if (m.has_wind()) {
    const auto& w = m.wind();
    const Eigen::Vector3d f = c.vec(w.force_rms_n(), "wind.force_rms_n");
    const Eigen::Vector3d q = c.vec(w.torque_rms_n_m(), "wind.torque_rms_n_m");
    c.check((f.array() >= 0).all(), "wind.force_rms_n", "each component must be >= 0");
    c.check((q.array() >= 0).all(), "wind.torque_rms_n_m", "each component must be >= 0");
    g.wind.force_rms = f;
    g.wind.torque_rms = q;
    if (w.has_mean_speed_m_per_s())
      g.wind.mean_speed = c.positive(w.mean_speed_m_per_s(), "wind.mean_speed_m_per_s");
    if (w.has_length_scale_m())
      g.wind.length_scale = c.positive(w.length_scale_m(), "wind.length_scale_m");
    if (w.has_min_frequency_hz())
      g.wind.min_frequency = c.positive(w.min_frequency_hz(), "wind.min_frequency_hz");
    if (w.has_max_frequency_hz())
      g.wind.max_frequency = c.positive(w.max_frequency_hz(), "wind.max_frequency_hz");
    c.check(g.wind.max_frequency > g.wind.min_frequency, "wind.max_frequency_hz",
            "must be > min_frequency_hz (" + num(g.wind.min_frequency) + " Hz)");
  }
  return g;
}

HexapodGeometry loadGeometry(const std::string& path) {
  auto file = loadTextProtoFile<pbc::HexapodGeometry>(path);
  return geometryFromMessage(file.message, file.where);
}

}  // namespace hexapod
