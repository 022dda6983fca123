#pragma once
// Quantities a person types, on every command line and in track files: a number followed by
// its unit, turned into SI. People type mm and deg; the wire carries m and rad. A non-zero value
// without a unit is refused: "x=10" could mean 10 m, a 10 000x mistake, and "--elevation 30"
// could mean 30 rad.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hexapod::cli {

/// A value that does not follow the unit grammar (missing, unknown or wrong-dimension unit, not
/// a finite number); the message names what was typed and lists the accepted units.
class QuantityError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class Dimension { Length, Angle, Time, Frequency, Force, Mass };

/// "a length", "an angle", ... for messages.
const char* dimensionName(Dimension dim);

/// SI factor of a unit name of `dim` ("mm" -> 1e-3, "deg" -> pi/180); false if unknown.
/// Length: m, mm, um, nm. Angle: rad, mrad, urad, deg, arcmin, arcsec. Time: s, ms, us, min, h.
/// Frequency: Hz, kHz. Force: N, kN. Mass: kg, t.
bool unitFactor(std::string_view unit, Dimension dim, double& factor);

/// The accepted unit names of `dim`, for messages ("m, mm, um, nm").
std::string unitList(Dimension dim);

/// Parses "10mm", "-2.5e-3m", "0.1deg", "1.5s", "0" (zero needs no unit); with per_s = n the
/// unit must end in "/s" (n = 1), "/s^2" or "/s2" (n = 2), "/s^3" or "/s3" (n = 3).
/// Throws QuantityError naming `token` (what the user typed; `text` when empty).
double parseQuantity(std::string_view text, Dimension dim, int per_s = 0,
                     std::string_view token = {});

/// "x,y,z,rx,ry,rz": three lengths then three angles, each with its unit (zero needs none).
/// Throws QuantityError naming the component.
std::array<double, 6> parsePose(std::string_view text);

/// Parses a plain finite number (the whole of `text`); false if it is not one.
bool parseNumber(std::string_view text, double& value);

/// `si` in `unit` of `dim` with up to `digits` significant digits, e.g. "30deg", "0.5s".
/// Throws QuantityError for a unit that is not one of `dim`.
std::string formatQuantity(double si, Dimension dim, std::string_view unit, int digits = 6);

}  // namespace hexapod::cli
