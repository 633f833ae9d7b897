#pragma once
// Writing one throw file (docs/log-format.md); used by the FlightRecorder's logger thread and by
// tools that build logs offline. Not real-time safe (HDF5, allocation).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/log/throw_log.hpp"

namespace dartcatch::io {

/// Samples lost to full rings during one throw (written as root attributes).
struct ThrowDrops {
  std::uint64_t cycles = 0;
  std::uint64_t frames = 0;
  std::uint64_t events = 0;
};

/// Key timings of a throw from its events, relative to the throw start [s] (session index).
struct ThrowTimings {
  bool has_detected = false, has_first_valid = false, has_settled = false, has_impact = false;
  double detected = 0.0, first_valid = 0.0, settled = 0.0, impact = 0.0;
  void add(const EventSample& e, double start_time);
};

/// The header row of session.csv.
[[nodiscard]] std::string session_index_header();

class ThrowFileWriter {
 public:
  ThrowFileWriter();
  ~ThrowFileWriter();
  ThrowFileWriter(const ThrowFileWriter&) = delete;
  ThrowFileWriter& operator=(const ThrowFileWriter&) = delete;

  /// Creates `path` (never overwrites: fails if it exists) with the header, the configuration
  /// texts and empty, extendible datasets. On failure fills `error` (naming the file).
  bool open(const std::filesystem::path& path, const RecorderParams& params,
            const ThrowHeader& header, const RecorderContext& context, std::string* error);
  bool append_cycles(std::span<const CycleSample> rows, std::string* error);
  bool append_frames(std::span<const FrameSample> rows, std::string* error);
  bool append_events(std::span<const EventSample> rows, std::string* error);
  /// Writes the outcome and the tracker's start (each if any), the drop counters and
  /// `complete = 1`, then closes the file.
  bool close(const ThrowOutcome* outcome, const ThrowStart* start, const ThrowDrops& drops,
             std::string* error);
  /// Closes without marking the file complete, ignoring errors.
  void abandon();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::uint64_t cycle_rows() const;
  [[nodiscard]] std::uint64_t frame_rows() const;
  [[nodiscard]] std::uint64_t event_rows() const;

  struct Impl;

 private:
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
};

/// Offline convenience (tests, tools): writes a complete file `path` from a ThrowLog's contents.
/// Throws LogError on failure.
void write_throw_log(const std::filesystem::path& path, const ThrowLog& log,
                     const RecorderParams& params);

}  // namespace dartcatch::io
