#pragma once
// The tracker's output as a flight-recorder frame row and back (io/log/throw_log.hpp holds the
// row; the log format knows nothing of the tracker's types).

#include "common/camera_frame.hpp"
#include "io/log/throw_log.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::runtime {

/// Copies a frame and the tracker's output for it into a row. Real-time safe (no allocation).
void fill_frame_sample(const CameraFrame& frame, const tracking::TrackerOutput& out,
                       io::FrameSample& sample);
/// The tracker output stored in a row (offline: replay).
[[nodiscard]] tracking::TrackerOutput tracker_output(const io::FrameSample& sample);

/// The tracker's start of a throw log (TrackingStage::start()). Real-time safe.
void fill_throw_start(bool turn,
                      const std::array<tracking::StuckDart, tracking::kMaxStuckDarts>& stuck,
                      int stuck_darts, io::ThrowStart& start);
/// … and back: `tracker` (as built) set to the log's start: its turn flag and the darts in the
/// board (offline: replay).
void restore_throw_start(const io::ThrowStart& start, tracking::Tracker& tracker);

}  // namespace dartcatch::runtime
