#pragma once
// Quantities on the command line and in track files: a number followed by its unit, turned
// into SI. People type mm and deg; the wire carries m and rad. A non-zero value without a
// unit is refused: "x=10" could mean 10 m, which would be a 10 000x mistake.
#include <stdexcept>
#include <string>
#include <string_view>

namespace hexapod::ctl {

/// A usage mistake (bad token, missing unit, unknown option): exit code 64.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Dimension { Length, Angle };

/// SI factor of a unit name of `dim` ("mm" -> 1e-3, "deg" -> pi/180); false if unknown.
/// Length: m, mm, um. Angle: rad, mrad, urad, deg, arcsec.
bool unitFactor(std::string_view unit, Dimension dim, double& factor);
/// The accepted unit names of `dim`, for messages ("m, mm, um").
const char* unitList(Dimension dim);

/// Parses "10mm", "-2.5e-3m", "0.1deg", "0" (zero needs no unit); with per_s = n the unit
/// must end in "/s" (n = 1), "/s^2" or "/s2" (n = 2), "/s^3" or "/s3" (n = 3).
/// Throws UsageError naming `token` (missing / unknown / wrong-dimension unit, not a finite
/// number). `token` is what the user typed, for the message; `text` the value part of it.
double parseQuantity(std::string_view text, Dimension dim, int per_s = 0,
                     std::string_view token = {});

/// Parses a plain finite number (the whole of `text`); false if it is not one.
bool parseNumber(std::string_view text, double& value);

}  // namespace hexapod::ctl
