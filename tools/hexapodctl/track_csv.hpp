#pragma once
// Track files for `hexapodctl track`: CSV of time-tagged user-frame poses. The header names
// every column with its unit (t_s, x_mm, rz_deg, ...); values are converted to SI on read.
// Blank lines and lines starting with '#' are skipped. Axis columns left out are 0.
#include <array>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod::ctl {

/// A bad track file: the message starts with "file:line:column: ".
class TrackFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrackRow {
  double t = 0;                                   ///< s from the start of the stream
  std::array<double, 3> translation = {0, 0, 0};  ///< m
  std::array<double, 3> rotation = {0, 0, 0};     ///< rad, rx ry rz (fixed axes)
};

/// Parses a whole track; `name` is used in messages. At least two rows, times >= 0 and
/// strictly increasing, every value finite. Throws TrackFileError.
std::vector<TrackRow> parseTrackCsv(std::istream& in, const std::string& name);
/// Opens and parses `path` (TrackFileError if it cannot be read).
std::vector<TrackRow> readTrackCsv(const std::string& path);

}  // namespace hexapod::ctl
