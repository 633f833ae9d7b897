#include "runtime/engine_health.hpp"

#include <algorithm>

namespace dartcatch::runtime {

void EngineHealth::on_frame(const io::FrameSample& f) {
  ++frames_seen_;
  camera_latency_ = 1e-9 * static_cast<double>(f.arrival_time_ns - f.capture_time_ns);
  markers_ = std::min(f.marker_count, kSnapshotMarkers);
  for (int i = 0; i < markers_; ++i) {
    const auto& p = f.marker_position[static_cast<std::size_t>(i)];
    raw_markers_[static_cast<std::size_t>(i)] = Vec3(p[0], p[1], p[2]);
  }
}

void EngineHealth::fill(Snapshot& s, std::int64_t now_ns, const PeriodicThread& control,
                        bool refresh_percentiles) {
  s.raw_marker_count = markers_;
  std::copy_n(raw_markers_.begin(), markers_, s.raw_markers.begin());
  if (window_.start_ns == 0) window_ = {now_ns, 0, frames_seen_};
  if (now_ns - window_.start_ns > 500'000'000) {
    const double dt = 1e-9 * static_cast<double>(now_ns - window_.start_ns);
    control_rate_ = static_cast<double>(window_.cycles) / dt;
    camera_rate_ = static_cast<double>(frames_seen_ - window_.frames) / dt;
    window_ = {now_ns, 0, frames_seen_};
  }
  s.control_rate = control_rate_;
  s.camera_rate = camera_rate_;
  s.camera_latency = camera_latency_;
  const PeriodicStats st = control.stats();
  s.overruns = static_cast<std::uint64_t>(st.overruns);
  s.control_cycles = static_cast<std::uint64_t>(st.cycles);
  if (refresh_percentiles) {
    frame_to_torque_.snapshot(hist_);
    latency_p50_ = 1e-9 * static_cast<double>(hist_.p50());
    latency_p99_ = 1e-9 * static_cast<double>(hist_.p99());
    latency_max_ = 1e-9 * static_cast<double>(hist_.max_ns);
    control.wake_latency().snapshot(hist_);
    wake_p99_ = 1e-9 * static_cast<double>(hist_.p99());
  }
  s.latency_p50 = latency_p50_;
  s.latency_p99 = latency_p99_;
  s.latency_max = latency_max_;
  s.wake_latency_p99 = wake_p99_;
}

}  // namespace dartcatch::runtime
