#pragma once
// A wind-like disturbance wrench on the payload, deterministic for a seed: per axis a sum of
// sinusoids at log-spaced frequencies over the spectrum's band, amplitudes from the von
// Karman shape (hexapod::WindSpectrum, from the geometry file's `wind`), random phases. The
// sum has exactly the configured rms and, for many components, Gaussian statistics
// (Shinozuka's spectral representation). docs/precision.md.
#include "hexapod/kinematics/environment.hpp"

#include <cstdint>
#include <vector>

namespace hexapod::plant {

class WindGenerator {
 public:
  /// Validates (std::invalid_argument naming the field). `components` per axis (>= 8).
  explicit WindGenerator(const WindSpectrum& spectrum, std::uint64_t seed = 1,
                         int components = 200);

  /// [force (N); torque (N m)] at time t (s), base frame, on / about the payload's COM.
  /// Allocation-free.
  Vector6d wrench(double t) const noexcept;

  const WindSpectrum& spectrum() const { return spectrum_; }
  /// The configured rms of each of the six axes.
  Vector6d rms() const;

 private:
  WindSpectrum spectrum_;
  std::vector<double> omega_;                                   // rad/s, shared by the axes
  std::vector<Eigen::Matrix<double, 6, 1>> amplitude_, phase_;  // per component
};

}  // namespace hexapod::plant
