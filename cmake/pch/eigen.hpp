// Precompiled for the math libraries and tools that use Eigen but not Fast DDS
// (cmake/HexapodBuildOptions.cmake). Third-party headers only.
#pragma once
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>
