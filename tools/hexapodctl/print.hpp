#pragma once
// How hexapodctl shows status, events and acknowledgements: mm / um / deg for people
// (labelled), SI in --json for scripts.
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
std::string formatEvent(const msg::HexapodEvent& e);

}  // namespace hexapod::ctl
