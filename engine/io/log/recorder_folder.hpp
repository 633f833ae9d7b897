#pragma once
// The recorder's folder beside the throw files (docs/log-format.md): the session index
// session.csv (one line per throw), the recovery of a folder a recorder left behind when it
// died (stale *.h5.part, a half-written index line), fsync. Used by FlightRecorder (its
// constructor and its logger thread). Not real-time safe.

#include <cstdint>
#include <filesystem>
#include <string>

#include "io/log/throw_log.hpp"
#include "io/log/throw_log_writer.hpp"

namespace dartcatch::io {

/// strerror(e) as a string.
[[nodiscard]] std::string errno_text(int e);
/// fsync of a file or (directory = true) a folder; false if it cannot be opened or synced.
bool fsync_path(const std::filesystem::path& p, bool directory);
/// Renames every stale `*.h5.part` of `folder` that no process holds open to `*.h5.broken` (a
/// free name); returns the number kept and appends what was done to `notes`.
std::uint64_t keep_stale_parts(const std::filesystem::path& folder, std::string& notes);
/// Cuts a half-written last line (no newline at the end) off `index`; notes what was removed.
void repair_index(const std::filesystem::path& index, bool sync, std::string& notes);
/// Appends the line of the closed throw `file` to `folder`/session.csv (with the header row if
/// the file is new), in one write that is undone if it was short (a full disk); fsync if `sync`.
/// `outcome` null: the throw ended without one. `rows`: cycles, frames, events written. False
/// with `*error` set if the line could not be written (the throw file itself is complete).
bool append_session_index(const std::filesystem::path& folder, bool sync,
                          const std::filesystem::path& file, const ThrowHeader& h,
                          const ThrowOutcome* outcome, const ThrowDrops& drops,
                          const ThrowTimings& timings, const std::uint64_t rows[3],
                          std::string* error);

}  // namespace dartcatch::io
