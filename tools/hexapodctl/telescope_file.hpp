#pragma once
// Telescope files for `hexapodctl telescope play`: CSV of time-tagged keyframes of the
// telescope's state, played as hexapod/TelescopeState (docs/telescope.md). The header names
// every column with its unit; values are converted to SI on read:
//   t_<time>            required: s, ms, min, h from the start of the play
//   el_<angle>          required: elevation (rad, deg, ...), 0 horizon .. 90 deg zenith
//   az_<angle>          azimuth (default 0)
//   structure_<K|degC>  the structure's temperature (default 293.15 K)
//   ambient_<K|degC>    the dome air (default: the structure's)
//   exposing            0 or 1 (no unit; default 0)
// Blank lines and lines starting with '#' are skipped. Between keyframes the numbers are
// interpolated linearly; `exposing` holds the value of the keyframe at or before the time.
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod::ctl {

/// A bad telescope file: the message starts with "file:line:column: " and names the column.
class TelescopeFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TelescopeKeyframe {
  double t = 0;                           ///< s from the start
  double elevation = 0;                   ///< rad
  double azimuth = 0;                     ///< rad
  double structure_temperature = 293.15;  ///< K
  double ambient_temperature = 293.15;    ///< K
  bool exposing = false;
};

/// Parses a whole file; `name` is used in messages. At least one keyframe, times >= 0 and
/// strictly increasing, elevations within 0..90 deg, temperatures within 150..350 K, every
/// value finite. Throws TelescopeFileError.
std::vector<TelescopeKeyframe> parseTelescopeCsv(std::istream& in, const std::string& name);
/// Opens and parses `path` (TelescopeFileError if it cannot be read).
std::vector<TelescopeKeyframe> readTelescopeCsv(const std::string& path);

/// The state at `t` (s): linear between the keyframes around it, the first before the first
/// and the last after the last; exposing from the keyframe at or before t.
TelescopeKeyframe telescopeAt(const std::vector<TelescopeKeyframe>& frames, double t);

}  // namespace hexapod::ctl
