#include "hexapod/plant/wind.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace hexapod::plant {

WindGenerator::WindGenerator(const WindSpectrum& spectrum, std::uint64_t seed, int components)
    : spectrum_(spectrum) {
  validate(spectrum_);
  if (components < 8) throw std::invalid_argument("WindGenerator: components must be >= 8");
  const auto n = static_cast<std::size_t>(components);
  omega_.resize(n);
  amplitude_.resize(n);
  phase_.resize(n);
  // Log-spaced bands; each component sits at its band's geometric centre.
  const double l0 = std::log(spectrum_.min_frequency), l1 = std::log(spectrum_.max_frequency);
  std::vector<double> power(n);
  double total = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double fa = std::exp(l0 + (l1 - l0) * static_cast<double>(k) / components);
    const double fb = std::exp(l0 + (l1 - l0) * static_cast<double>(k + 1) / components);
    const double f = std::sqrt(fa * fb);
    omega_[k] = 2 * M_PI * f;
    power[k] = vonKarmanShape(f, spectrum_.mean_speed, spectrum_.length_scale) * (fb - fa);
    total += power[k];
  }
  const Vector6d r = rms();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 2 * M_PI);
  for (std::size_t k = 0; k < n; ++k) {
    // sum a_k^2 / 2 = rms^2 over the band.
    amplitude_[k] = r * std::sqrt(2.0 * power[k] / total);
    for (int a = 0; a < 6; ++a) phase_[k](a) = u(rng);
  }
}

Vector6d WindGenerator::rms() const {
  Vector6d r;
  r << spectrum_.force_rms, spectrum_.torque_rms;
  return r;
}

Vector6d WindGenerator::wrench(double t) const noexcept {
  Vector6d w = Vector6d::Zero();
  for (std::size_t k = 0; k < omega_.size(); ++k)
    for (int a = 0; a < 6; ++a) w(a) += amplitude_[k](a) * std::cos(omega_[k] * t + phase_[k](a));
  return w;
}

}  // namespace hexapod::plant
