#pragma once
// How hexapodctl shows status, events, acknowledgements and the progress of a motion: mm / um /
// deg for people (labelled), SI in --json for scripts. No DDS: unit-tested in
// tests/unit/hexapodctl.
#include <hexapod/idl/CommandAck.h>
#include <hexapod/idl/HexapodStatus.h>

#include <cstdint>
#include <string>

namespace hexapod::ctl {

const char* stateName(msg::HexapodState s);
const char* resultName(msg::AckResult r);
const char* kindName(msg::CommandKind k);

/// A multi-line, labelled block (one-shot `status`). `now_ns`: wall clock, for the age.
std::string formatStatus(const msg::HexapodStatus& s, std::uint64_t now_ns);
/// One line per sample (`status --watch`).
std::string formatStatusLine(const msg::HexapodStatus& s);
/// One JSON object, SI units (`status --json`).
std::string statusJson(const msg::HexapodStatus& s);
/// "<ISO time> event: FROM -> TO (command N): text"; an event published before `watch_start_ns`
/// (wall clock) is one the durable QoS replays, marked "(before this watch)".
std::string formatEvent(const msg::HexapodEvent& e, std::uint64_t watch_start_ns = 0);

/// "2026-12-19T18:40:01.123Z": wall-clock ns as ISO 8601 UTC, ms.
std::string isoUtc(std::uint64_t wall_ns);
/// What an ACCEPTED ack planned: "12.4 s, 10.000 mm, 0.0000 deg" ("open-ended" for a track).
std::string formatPlan(const msg::CommandAck& accepted);
/// One progress line: the state, elapsed / remaining s of the planned duration, the way still
/// to go (target - commanded: mm, deg) and the pose error (commanded - estimated: um, arcsec).
/// `status` null: none received yet (times only).
std::string formatProgress(double elapsed_s, const msg::CommandAck& accepted,
                           const msg::HexapodStatus* status);

/// Where progress lines go and how often: on a terminal one line rewritten in place ("\r",
/// erase to the end) at every update; on a pipe or file whole lines, each with its UTC time, at
/// most one per second (a log must not fill with carriage returns).
class ProgressLine {
 public:
  explicit ProgressLine(bool terminal) : terminal_(terminal) {}
  /// What to write for `line` at `now_s` (a steady clock) and wall time `wall_ns`; "" if
  /// nothing (a pipe within a second of the last line).
  std::string update(const std::string& line, double now_s, std::uint64_t wall_ns);
  /// What to write before any other output: ends the terminal line ("\n") if one is shown.
  std::string finish();

 private:
  bool terminal_;
  bool shown_ = false;
  double last_s_ = 0;
};

}  // namespace hexapod::ctl
