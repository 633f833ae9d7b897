#pragma once
// The data side of replay and inspection (issue 8 "Replay and inspection"), no widgets: what the
// throw browser lists of one log file, the playback clock, the sample shown at a playback time,
// the engine Snapshot rebuilt from a log's rows (the views draw snapshots; nothing is simulated
// here), the plotted signals of a log (and of a re-run) and their CSV export.
//
// Replay is tied to sample timestamps, never to the UI timer (PlotJuggler #486): the playback
// time advances by wall-clock elapsed × speed (PlaybackClock::advance), and the sample shown is
// the last one at or before the playback time, found by binary search (index_at).
// Offline: everything here allocates; nothing is real-time.

#include <QColor>
#include <QDateTime>
#include <QString>
#include <QStringList>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "model/dartboard.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/replay/motion_replay.hpp"
#include "runtime/replay/tracking_replay.hpp"
#include "ui/signal_plot.hpp"
#include "ui/signal_store.hpp"

namespace dartcatch::ui {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// What the throw browser shows of one file (io::read_throw_log, or the reader's message).
struct ThrowEntry {
  std::filesystem::path path;
  QString file;        ///< file name
  qint64 size = 0;     ///< [bytes]
  QDateTime modified;  ///< file modification time (cache key with size)
  bool readable = false;
  bool loading = false;     ///< listed, being read (browser: a background thread)
  QString error;            ///< the reader's message (io::LogError::what) if !readable
  int index = 0;            ///< throw counter of the session
  QDateTime wall_time;      ///< begin_throw, local time
  double start_time = 0.0;  ///< engine time of begin_throw [s]
  QString target;           ///< "T20"
  QString area;             ///< area hit ("T20", "MISS", "OFF"); "" without outcome
  QString profile;          ///< simulated thrower profile
  bool has_outcome = false;
  bool has_impact = false;
  /// A dart was thrown in the episode: an impact, the tracker's throw detection or the
  /// simulation's release in it (false: armed and stopped or disarmed without a throw).
  bool thrown = false;
  bool hit = false;             ///< area == target
  double miss_distance = kNaN;  ///< [m]
  /// Key timings relative to `reference_time` [s] (NaN: no such event in the log).
  double detection = kNaN, first_prediction = kNaN, settled = kNaN, impact = kNaN;
  double reference_time = 0.0;  ///< the release (simulation) or, if unknown, begin_throw [s]
  bool from_release = false;    ///< reference_time is the release
  int cycles = 0, frames = 0;
};

/// The browser row of a log that was read.
[[nodiscard]] ThrowEntry summarize_throw(const io::ThrowLog& log);
/// Reads `path` (io::read_throw_log) and summarises it; an unreadable file gives readable =
/// false and the reader's message, never an exception.
[[nodiscard]] ThrowEntry read_throw_entry(const std::filesystem::path& path);

/// Last index i with times[i] ≤ t (binary search; times ascending); 0 if t precedes them all,
/// −1 if `times` is empty.
[[nodiscard]] std::ptrdiff_t index_at(std::span<const double> times, double t);

/// Playback time [s] over [begin, end]: paused or playing at `speed` × wall clock. The owner
/// calls advance() with the wall time elapsed (the window from a QElapsedTimer on its UI timer,
/// tests directly), so playback follows the timestamps whatever the UI frame rate.
class PlaybackClock {
 public:
  static constexpr double kMinSpeed = 0.05;
  static constexpr double kMaxSpeed = 4.0;

  void setRange(double begin, double end);
  /// Adds wall_seconds × speed while playing; stops (pauses) at the end. Returns the new time.
  double advance(double wall_seconds);
  void seek(double t);  ///< clamped to the range
  void play();          ///< from the beginning if at the end
  void pause() { playing_ = false; }
  void setSpeed(double speed);  ///< clamped to [kMinSpeed, kMaxSpeed]
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] double speed() const { return speed_; }
  [[nodiscard]] bool playing() const { return playing_; }
  [[nodiscard]] double begin() const { return begin_; }
  [[nodiscard]] double end() const { return end_; }

 private:
  double begin_ = 0.0, end_ = 0.0, time_ = 0.0, speed_ = 1.0;
  bool playing_ = false;
};

/// A log opened for playback: the rows plus their timestamps (for index_at) and its events in
/// time order.
struct ReplayLog {
  io::ThrowLog log;
  config::Config config;  ///< rebuilt from the log's /config (config::load_logged_config)
  /// "" if the log's /config was complete, else which keys took the shipped defaults.
  std::string config_note;
  std::vector<double> cycle_times, frame_times;
  std::vector<io::EventSample> events;  ///< sorted by time
  double begin = 0.0, end = 0.0;        ///< first and last timestamp of any row [s]
};
/// Throws io::LogError (unreadable) or std::exception from the configuration parser.
[[nodiscard]] ReplayLog open_replay_log(const std::filesystem::path& path);

/// Event kinds drawn as markers on the timeline and the plots.
[[nodiscard]] bool is_marker_event(std::uint8_t kind);
[[nodiscard]] QColor event_color(std::uint8_t kind);
[[nodiscard]] QString event_label(std::uint8_t kind);  ///< short: "detected", "first pred."

/// The engine Snapshot at playback time t, from the cycle and the frame shown at t (index_at):
/// set-points, x̂, true pose, forces, torques, catch state, raw markers, the dart's assigned
/// markers, the predicted impact, the target point on the board at x̂, and the throw's outcome
/// once its impact time has passed. No predicted path (that would need the flight model).
[[nodiscard]] runtime::Snapshot snapshot_at(const ReplayLog& r, double t,
                                            const model::Dartboard& board);

/// One plotted trace as numbers: samples (t [s], value [unit of the chart]); NaN values are gaps
/// (series_of: the store's samples of a PlotTrace).
struct ReplaySeries {
  QString name;
  QColor color;
  bool dashed = false;   ///< re-run overlay
  bool scatter = false;  ///< sparse samples (valid predictions only)
  std::vector<double> t, v;
};
/// One chart: a title, the y label, its series.
struct ReplayChart {
  QString title;
  QString y_label;
  std::vector<ReplaySeries> series;
};
/// The replay's signals, in the one store of the plots: the log's cycles and frames
/// (append_cycles, append_frames, the same cycle signals as live telemetry), with a re-run its
/// tracking outputs ("x_set re-run", "y_set re-run", "φ_set re-run", "x_p re-run", "y_p re-run")
/// and with its motion re-run the re-simulated x̂ ("x_est re-run", "y_est re-run",
/// "φ_est re-run"). Clears the store first.
void fill_replay_store(SignalStore& store, const ReplayLog& r, const replay::ReplayResult* rerun,
                       const replay::MotionReplayResult* motion = nullptr);
/// The charts of a log: set-point x/y, φ, predicted impact, board pose x/y, board φ, cable
/// forces; with a re-run (`rerun`) its set-point and prediction as dashed overlays in the first
/// three, and with its motion re-run (`motion`) the re-simulated board pose x̂ dashed in the
/// board pose charts.
[[nodiscard]] std::vector<PlotChart> replay_charts(bool rerun, bool motion);
/// A trace's samples from the store in display units, t in seconds (read-outs, CSV, tests).
[[nodiscard]] ReplaySeries series_of(const PlotTrace& trace, const SignalStore& store);

/// Value of a series at t: the last sample at or before t (NaN before the first).
[[nodiscard]] double value_at(const ReplaySeries& s, double t);

/// Writes the series with samples in [t0, t1] as CSV: header `time,<name>,…`, one row per
/// distinct timestamp of any series (ascending), a cell empty where that series has no sample
/// at that time; 17 significant digits. Returns the number of data rows; throws
/// std::runtime_error naming the file if it cannot be written.
std::size_t write_series_csv(const std::filesystem::path& file,
                             std::span<const ReplaySeries> series, double t0, double t1);

/// Configuration of a re-run: the log's configuration texts with `assignments`
/// ("<file>.<key>=<value>", the tuning panel's fields) applied, rebuilt by the engine's parsers.
/// Throws with the parser's message.
[[nodiscard]] config::Config rerun_config(const io::ThrowLog& log,
                                          const std::vector<std::string>& assignments);

/// The re-run summary in words ("identical to the recorded run" or what differs).
[[nodiscard]] QString rerun_summary(const replay::ReplayResult& r);
/// The motion re-run in words: "recorded T20 0.8 mm · re-run T20 1.4 mm, board settled 12 ms
/// later", where the impact point came from, and how closely the re-simulation with the logged
/// tracker outputs follows the recorded pose.
[[nodiscard]] QString motion_summary(const replay::MotionReplayResult& m);
/// The re-run's board pose x̂ at playback time t (the last sample at or before t); nullopt
/// before the first sample.
[[nodiscard]] std::optional<Pose> rerun_pose_at(const replay::MotionReplayResult& m, double t);

}  // namespace dartcatch::ui
