#pragma once
// The telescope's environment as the math sees it: thermal expansion of the hexapod's parts
// (coefficients from the geometry file, `thermal`), the sensor-length correction the
// estimator applies from measured temperatures, the wind spectrum on the payload (`wind`)
// and the Cramer-Rao bound of a pose measured by six length sensors. Plain structs, Eigen
// only. Models, parameters and sources: docs/precision.md.
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"

namespace hexapod {

/// Linear thermal expansion of the hexapod's parts about a reference temperature at which
/// the geometry file's numbers hold. Coefficients in 1/K (steel ~1.2e-5, Invar ~1.2e-6).
struct ThermalModel {
  double reference_temperature = 293.15;  ///< K
  /// Actuators (screw, nut, tube): the leg's natural length grows by alpha L0 dT, where L0
  /// is its length at home. The motor encoders do not see it.
  double actuator_expansion = 0;
  /// Base and platform structure: the radii (x, y in their frames) of the actuator joints
  /// scale by 1 + alpha dT_structure.
  double structure_expansion = 0;
  /// The sensor joints' mounting rings: the radii of the sensor joints scale by
  /// 1 + alpha dT_structure (the structure temperature; 0: they do not move).
  double sensor_mount_expansion = 0;
  /// Sensor bars (the scale and its carrier): a bar at dT reads L (1 - alpha dT).
  double sensor_bar_expansion = 0;
  /// K, accuracy of each temperature measurement (bars and structure): the simulation draws
  /// a constant error per probe uniformly within +-this.
  double temperature_error = 0;
};

/// Throws std::invalid_argument naming the field (coefficients finite, |alpha| < 1e-3,
/// reference > 0 K, error >= 0).
void validate(const ThermalModel& m);

/// Temperatures of the hexapod's parts (K).
struct Temperatures {
  Vector6d actuators = Vector6d::Constant(293.15);
  Vector6d sensor_bars = Vector6d::Constant(293.15);
  double structure = 293.15;
  static Temperatures uniform(double t) {
    Temperatures x;
    x.actuators.setConstant(t);
    x.sensor_bars.setConstant(t);
    x.structure = t;
    return x;
  }
};

/// The leg set with every joint's radius (x, y in its frame; z kept) scaled: base joints by
/// `base_scale`, platform joints by `platform_scale`.
LegSet scaleJointRadii(const LegSet& legs, double base_scale, double platform_scale);

/// The estimator's thermal correction, in place and allocation-free: sensor readings taken
/// with bars at `bar_temperatures` and mounts at `structure_temperature` (measured, K) ->
/// the lengths the nominal geometry would show at the same pose. The bar term is exact
/// (L / (1 - alpha dT)); the mount term is linearised at `near` (the last pose: its error is
/// O((alpha dT)^2 L) ~ 1e-10 m for 10 K of Invar).
void correctSensorLengths(const ThermalModel& m, const LegSet& nominal_sensors, const Pose& near,
                          const Vector6d& bar_temperatures, double structure_temperature,
                          Vector6d& lengths) noexcept;

/// The plant's side of the same model: what the sensors read at `pose` with the true
/// temperatures (bars shortening the reading, mounts moving the joints; exact).
Vector6d thermalSensorReadings(const ThermalModel& m, const LegSet& nominal_sensors,
                               const Pose& pose, const Temperatures& t);

/// A wind-like disturbance wrench on the payload: per axis a stationary Gaussian process
/// with the von Karman longitudinal-turbulence shape
///   S(f) ~ 1 / (1 + 70.8 (f L / U)^2)^(5/6)
/// (force ~ rho Cd A U u': the force spectrum follows the velocity spectrum), band-limited to
/// [min_frequency, max_frequency] and scaled to the given rms. Off when every rms is 0.
struct WindSpectrum {
  Eigen::Vector3d force_rms = Eigen::Vector3d::Zero();   ///< N, base axes, on the COM
  Eigen::Vector3d torque_rms = Eigen::Vector3d::Zero();  ///< N m, base axes, about the COM
  double mean_speed = 5;                                 ///< m/s, U
  double length_scale = 20;                              ///< m, L (turbulence integral scale)
  double min_frequency = 0.01;                           ///< Hz
  double max_frequency = 20;                             ///< Hz
  bool enabled() const { return force_rms.squaredNorm() > 0 || torque_rms.squaredNorm() > 0; }
};

/// Throws std::invalid_argument naming the field.
void validate(const WindSpectrum& w);

/// Normalised one-sided von Karman shape at f (Hz) for U, L: 4 (L/U) / (1 + 70.8 (fL/U)^2)^(5/6)
/// (its integral over 0..inf is 1).
double vonKarmanShape(double f, double mean_speed, double length_scale);

/// The Cramer-Rao bound of the pose from six length sensors each read with independent
/// Gaussian noise `sigma` (m): cov >= sigma^2 (J^T J)^-1 with J the sensor length Jacobian at
/// `pose` (retract() parameterisation: [m; rad]). With six sensors and six unknowns the
/// bound is sigma^2 J^-1 J^-T, and an unbiased estimator that inverts the kinematics exactly
/// attains it to first order.
Matrix6d poseCovarianceBound(const LegSet& sensors, const Pose& pose, double sigma);

}  // namespace hexapod
