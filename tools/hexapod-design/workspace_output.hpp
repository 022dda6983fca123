#pragma once
// Workspace slice files: CSV (SI) and a plot (PNG + SVG) by gnuplot, else matplotlib.
#include "analyses.hpp"
#include "hexapod/design/workspace.hpp"

namespace hexapod::design_tool {

/// Writes <dir>/workspace_<plane>.csv, <dir>/workspace_<plane>.gp (the gnuplot script) and
/// the plots <dir>/workspace_<plane>.png and .svg. Creates `dir`. Throws std::runtime_error
/// when a file cannot be written; a missing plotting tool is a note, not an error.
WrittenFiles writeSliceFiles(const design::Slice& slice, const std::string& plane,
                             const std::string& dir, const std::string& geometry_name);

}  // namespace hexapod::design_tool
