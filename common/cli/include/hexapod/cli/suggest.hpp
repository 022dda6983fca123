#pragma once
// Edit distance, for "did you mean" answers (the command lines, hexapod-log's topic and field
// names). Without CLI11, so a file that only ranks names does not pay for its header.
#include <cstddef>
#include <string>

namespace hexapod::cli {

/// Levenshtein distance (insertions, deletions, substitutions; case-sensitive).
std::size_t editDistance(const std::string& a, const std::string& b);

}  // namespace hexapod::cli
