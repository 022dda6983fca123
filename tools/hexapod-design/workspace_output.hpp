#pragma once
// Workspace slice files: CSV (SI) and a plot (PNG + SVG) by gnuplot, else matplotlib.
#include "analyses.hpp"
#include "hexapod/design/workspace.hpp"

namespace hexapod::design_tool {

/// Writes <dir>/workspace_<plane>.csv, the gnuplot script <dir>/workspace_<plane>.gp (always:
/// it is the plot's whole description, data and style, and what the docs' drift check
/// compares) and the plots <dir>/workspace_<plane>.png and .svg, by gnuplot or else by
/// /usr/bin/python3 with matplotlib (<dir>/workspace_<plane>.py). Creates `dir`. Throws
/// std::runtime_error when a file cannot be written; a missing plotting tool is a note.
WrittenFiles writeSliceFiles(const design::Slice& slice, const std::string& plane,
                             const std::string& dir, const std::string& geometry_name,
                             const design::DesignModel& model);

}  // namespace hexapod::design_tool
