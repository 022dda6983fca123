#include "hexapod/kinematics/environment.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hexapod {

namespace {
void requireCoefficient(double a, const char* name) {
  if (!std::isfinite(a) || std::abs(a) >= 1e-3)
    throw std::invalid_argument(std::string("ThermalModel.") + name +
                                " (1/K) must be finite and |alpha| < 1e-3");
}
void requireNonNegative(double v, const std::string& name) {
  if (!(v >= 0) || !std::isfinite(v))
    throw std::invalid_argument(name + " must be finite and >= 0");
}
}  // namespace

void validate(const ThermalModel& m) {
  if (!(m.reference_temperature > 0) || !std::isfinite(m.reference_temperature))
    throw std::invalid_argument("ThermalModel.reference_temperature (K) must be finite and > 0");
  requireCoefficient(m.actuator_expansion, "actuator_expansion");
  requireCoefficient(m.structure_expansion, "structure_expansion");
  requireCoefficient(m.sensor_mount_expansion, "sensor_mount_expansion");
  requireCoefficient(m.sensor_bar_expansion, "sensor_bar_expansion");
  requireNonNegative(m.temperature_error, "ThermalModel.temperature_error (K)");
}

void validate(const WindSpectrum& w) {
  if (!w.force_rms.allFinite() || (w.force_rms.array() < 0).any())
    throw std::invalid_argument("WindSpectrum.force_rms (N) must be finite and >= 0");
  if (!w.torque_rms.allFinite() || (w.torque_rms.array() < 0).any())
    throw std::invalid_argument("WindSpectrum.torque_rms (N m) must be finite and >= 0");
  if (!(w.mean_speed > 0) || !std::isfinite(w.mean_speed))
    throw std::invalid_argument("WindSpectrum.mean_speed (m/s) must be finite and > 0");
  if (!(w.length_scale > 0) || !std::isfinite(w.length_scale))
    throw std::invalid_argument("WindSpectrum.length_scale (m) must be finite and > 0");
  if (!(w.min_frequency > 0) || !std::isfinite(w.min_frequency))
    throw std::invalid_argument("WindSpectrum.min_frequency (Hz) must be finite and > 0");
  if (!(w.max_frequency > w.min_frequency) || !std::isfinite(w.max_frequency))
    throw std::invalid_argument(
        "WindSpectrum.max_frequency (Hz) must be finite and > min_frequency");
}

LegSet scaleJointRadii(const LegSet& legs, double base_scale, double platform_scale) {
  LegSet out = legs;
  for (int n = 0; n < 6; ++n) {
    out.base[n].head<2>() *= base_scale;
    out.platform[n].head<2>() *= platform_scale;
  }
  return out;
}

void correctSensorLengths(const ThermalModel& m, const LegSet& s, const Pose& near,
                          const Vector6d& bar, double structure, Vector6d& lengths) noexcept {
  const double e = m.sensor_mount_expansion * (structure - m.reference_temperature);
  const Eigen::Matrix3d R = near.R();
  for (int n = 0; n < 6; ++n) {
    // Bars: a bar at dT reads L (1 - alpha dT).
    const double shrink = 1.0 - m.sensor_bar_expansion * (bar(n) - m.reference_temperature);
    double l = lengths(n) / shrink;
    if (e != 0) {
      // Mounts: joints moved radially by e r; the length changes by u . (d platform - d base).
      const Eigen::Vector3d rp = R * s.platform[n];
      const Eigen::Vector3d lv = rp + near.position - s.base[n];
      const Eigen::Vector3d u = lv / lv.norm();
      Eigen::Vector3d dp = Eigen::Vector3d::Zero(), db = Eigen::Vector3d::Zero();
      dp.head<2>() = e * s.platform[n].head<2>();
      db.head<2>() = e * s.base[n].head<2>();
      l -= u.dot(R * dp - db);
    }
    lengths(n) = l;
  }
}

Vector6d thermalSensorReadings(const ThermalModel& m, const LegSet& s, const Pose& pose,
                               const Temperatures& t) {
  const double e = 1.0 + m.sensor_mount_expansion * (t.structure - m.reference_temperature);
  Vector6d l = legLengths(scaleJointRadii(s, e, e), pose);
  for (int n = 0; n < 6; ++n)
    l(n) *= 1.0 - m.sensor_bar_expansion * (t.sensor_bars(n) - m.reference_temperature);
  return l;
}

double vonKarmanShape(double f, double U, double L) {
  const double x = f * L / U;
  return 4.0 * (L / U) / std::pow(1.0 + 70.8 * x * x, 5.0 / 6.0);
}

Matrix6d poseCovarianceBound(const LegSet& sensors, const Pose& pose, double sigma) {
  const Matrix6d J = lengthJacobian(sensors, pose);
  const Matrix6d Ji = J.inverse();
  return sigma * sigma * Ji * Ji.transpose();
}

}  // namespace hexapod
