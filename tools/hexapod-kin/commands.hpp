#pragma once
// hexapod-kin request handlers (issue 2 section 3): one JSON request in, one JSON line out.
#include <string>

namespace hexapod::kin {

/// The subcommands: "fk", "ik", "forces", "resolution".
bool isCommand(const std::string& command);

/// Answers one request line of `command`. Never throws; a malformed or impossible request
/// gives {"error": "..."}. No NaN or inf in the output (an infinite condition number is
/// written as 1.7976931348623157e+308).
std::string handleRequest(const std::string& command, const std::string& text);

}  // namespace hexapod::kin
