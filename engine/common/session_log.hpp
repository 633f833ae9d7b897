#pragma once
// The session log (spdlog): what the non-real-time threads have to say — engine set-up and
// shutdown, the NatNet handshake, real-time grants refused, drive-bus sessions of the simulator,
// the CLI's long commands, the window's engine — with a time stamp and a level, on the console
// (stderr, from --log-level on) and in DIR/session.log beside the throw logs of DIR (every level
// from debug). docs/log-format.md "Session log".
//
// Never from the 8 kHz control cycle or the tracking thread's per-frame path: spdlog formats
// into heap memory and locks its sinks. Those report through counters and log events instead.
// Before start_session_log() (tests, tools) spdlog's default logger prints info and above to
// stdout; no_session_log() silences it to warnings on stderr.

#include <spdlog/spdlog.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace dartcatch {

/// The levels --log-level takes, lowest first.
inline constexpr std::string_view kLogLevels[] = {"trace", "debug", "info", "warn", "error", "off"};

/// "trace" … "off" → the spdlog level; throws std::invalid_argument naming the allowed ones.
[[nodiscard]] spdlog::level::level_enum parse_log_level(std::string_view text);

/// Makes the default logger `program`'s: console (stderr) at `console_level` as
/// "PROGRAM: message" (as the programs wrote to stderr before), and, if `folder` is not empty,
/// `folder`/session.log appended with "[2026-01-31 12:00:00.123] [info] message" at debug and
/// above, flushed at every info line. Creates `folder`. Returns the file ("" if none). Throws
/// std::runtime_error if the file cannot be opened. Not real-time safe.
std::filesystem::path start_session_log(const std::string& program,
                                        const std::filesystem::path& folder,
                                        spdlog::level::level_enum console_level);

}  // namespace dartcatch
