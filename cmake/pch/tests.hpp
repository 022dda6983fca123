// Precompiled for every Catch2 test target (cmake/HexapodBuildOptions.cmake). Third-party
// headers only: a project header here would rebuild every test on each change to it.
#pragma once
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>
