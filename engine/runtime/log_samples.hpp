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

}  // namespace dartcatch::runtime
