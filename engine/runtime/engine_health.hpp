#pragma once
// The health figures of the paced engine's snapshot (engine_api.hpp Snapshot): control and
// camera rates over 0.5 s windows, the camera latency, the raw markers of the newest frame, the
// frame → torque latency and the control thread's wake latency percentiles. Control thread
// only; nothing allocates.

#include <array>
#include <cstdint>

#include "io/log/throw_log.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/rt/executor.hpp"
#include "runtime/rt/latency_histogram.hpp"

namespace dartcatch::runtime {

class EngineHealth {
 public:
  /// A frame the tracking thread processed.
  void on_frame(const io::FrameSample& f);
  /// A control cycle that used a tracking message whose frame was handed over at `handed_ns`.
  void on_torque(std::int64_t handed_ns, std::int64_t now_ns) {
    frame_to_torque_.record(now_ns - handed_ns);
  }
  void on_cycle() { ++window_.cycles; }

  /// Fills the snapshot's health fields at `now_ns`; the percentiles are refreshed when
  /// `refresh_percentiles` (they scan 1,024 bins: a few Hz is enough).
  void fill(Snapshot& s, std::int64_t now_ns, const PeriodicThread& control,
            bool refresh_percentiles);

 private:
  struct RateWindow {
    std::int64_t start_ns = 0;
    long cycles = 0;
    std::uint64_t frames = 0;
  } window_;
  std::uint64_t frames_seen_ = 0;
  double control_rate_ = 0.0, camera_rate_ = 0.0, camera_latency_ = 0.0;
  int markers_ = 0;
  std::array<Vec3, kSnapshotMarkers> raw_markers_{};
  LatencyHistogram frame_to_torque_;
  HistogramSnapshot hist_;
  double latency_p50_ = 0.0, latency_p99_ = 0.0, latency_max_ = 0.0, wake_p99_ = 0.0;
};

}  // namespace dartcatch::runtime
