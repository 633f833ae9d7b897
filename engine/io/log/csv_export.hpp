#pragma once
// CSV export of a throw log for PlotJuggler and spreadsheets (docs/log-format.md "CSV"): one
// file per rate — <stem>_cycles.csv (8 kHz control cycles), <stem>_frames.csv (camera frames) —
// plus <stem>_events.csv. Header row; the first column is `time` in seconds (engine clock);
// vector fields are one column per element, `name/i` (matrices `name/i/j`), which PlotJuggler
// shows as a tree. Offline: allocates, throws LogError.

#include <filesystem>
#include <vector>

#include "io/log/throw_log.hpp"

namespace dartcatch::io {

/// Writes the three files into `out_dir` (created if missing), named after log.path's stem.
/// Refuses (LogError naming the file) if any of them exists unless `overwrite`; then nothing
/// is written. Each file is written to "<name>.tmp" and renamed. Returns the files written.
std::vector<std::filesystem::path> export_csv(const ThrowLog& log,
                                              const std::filesystem::path& out_dir, bool overwrite);

}  // namespace dartcatch::io
