#pragma once
// SignalStore (issue 15 item 4): the one data model of the plots, live and replay (PlotJuggler's
// lesson: loaders and streamers fill the same store; a replay is a time cursor over it). Named
// signals of (t [ns, int64], value [SI unit]) samples in time order. Filled by the live
// telemetry (append_telemetry: runtime::TelemetrySample drained from the engine) and by the log
// loader (append_cycles, append_frames: a throw log's rows); the cycle signals of both go
// through one function, so the same data gives the same series. The plot widget (SignalPlot)
// reads the store and converts to display units.
//
// Retention is explicit: a store made with `retention` N > 0 keeps the newest N samples of each
// signal (the oldest dropped, O(1) per push); 0 keeps every sample (a log). Plain C++; allocates
// (not real-time: the GUI thread).
//
// Signal names (SI units): x_d y_d φ_d (shaped set-point x_d), x_est y_est φ_est (x̂), e_x e_y e_φ
// (x̂ − x_d), τ1…τ6 (τ* [N]), T1…T6 (T_d [N·m]), frame (sideways frame displacement [m]),
// x_p y_p (predicted impact, NaN when not valid); from the log's frames also x_set y_set φ_set
// (the set-point tracking asked for, NaN when not valid).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/types.hpp"
#include "runtime/engine_api.hpp"

namespace dartcatch::ui {

/// Seconds → the store's nanoseconds (rounded).
[[nodiscard]] inline std::int64_t to_ns(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * 1e9));
}
[[nodiscard]] inline double to_seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

/// One signal's samples, ascending in time; NaN values are gaps.
struct SignalSeries {
  std::string name;
  std::deque<std::int64_t> t;  ///< [ns]
  std::deque<double> v;        ///< [SI unit]

  [[nodiscard]] std::size_t size() const { return t.size(); }
  [[nodiscard]] bool empty() const { return t.empty(); }
  /// First index with t[i] ≥ t_ns.
  [[nodiscard]] std::size_t lower_bound(std::int64_t t_ns) const;
  /// Value of the last sample at or before t_ns (NaN before the first).
  [[nodiscard]] double value_at(std::int64_t t_ns) const;
};

class SignalStore {
 public:
  /// `retention`: samples kept per signal (0 = all).
  explicit SignalStore(std::size_t retention = 0) : retention_(retention) {}

  /// The id of signal `name`, made (empty) on first use.
  int signal(std::string_view name);
  /// Appends one sample (t ascending per signal; an older one is ignored).
  void push(int id, std::int64_t t_ns, double value);
  /// The signal by name (nullptr: none of that name).
  [[nodiscard]] const SignalSeries* find(std::string_view name) const;
  [[nodiscard]] const SignalSeries& series(int id) const {
    return series_[static_cast<std::size_t>(id)];
  }
  [[nodiscard]] const std::vector<SignalSeries>& all() const { return series_; }
  /// Every sample gone (the signals stay).
  void clear();
  [[nodiscard]] std::size_t retention() const { return retention_; }
  /// First and last time stamp of any sample [ns] (0, 0 when empty).
  [[nodiscard]] std::int64_t begin_ns() const;
  [[nodiscard]] std::int64_t end_ns() const;
  /// Incremented by every push and clear (the plots redraw when it changed).
  [[nodiscard]] std::uint64_t revision() const { return revision_; }

 private:
  std::size_t retention_;
  std::vector<SignalSeries> series_;
  std::uint64_t revision_ = 0;
};

/// What one control cycle contributes to the store, from either source.
struct CycleSignals {
  std::int64_t t = 0;  ///< [ns]
  Pose setpoint = Pose::Zero();
  Pose pose = Pose::Zero();
  CableVector cable_force = CableVector::Zero();
  CableVector motor_torque = CableVector::Zero();
  double frame_displacement = 0.0;
};
/// The cycle signals (x_d … frame, e_* = pose − setpoint) of one cycle.
void push_cycle(SignalStore& store, const CycleSignals& c);

/// Live: the engine's decimated telemetry (cycle signals, and x_p, y_p).
void append_telemetry(SignalStore& store, std::span<const runtime::TelemetrySample> samples);
/// A log's control cycles (cycle signals).
void append_cycles(SignalStore& store, std::span<const io::CycleSample> cycles);
/// A log's camera frames: x_set, y_set, φ_set and x_p, y_p.
void append_frames(SignalStore& store, std::span<const io::FrameSample> frames);

}  // namespace dartcatch::ui
