#pragma once
// Basic types shared by every math library. SI units: m, rad, N, s.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <stdexcept>
#include <string>

namespace hexapod {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
/// Six 3-D points, one per leg, indexed 0..5 (leg n of the papers is index n-1).
using Points6 = std::array<Eigen::Vector3d, 6>;

/// Thrown for a geometry that cannot be used (degenerate, singular); the message names
/// what is wrong and the number that shows it.
class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown for a request that cannot be honoured (inconsistent lengths, ambiguous pose...).
class KinematicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hexapod
