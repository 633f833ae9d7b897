#include "runtime/replay/tracking_replay.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "io/log/log_schema.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/log_samples.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::replay {

using io::FrameSample;
using io::ThrowLog;

namespace {

ReplayFrameRun run_of(const FrameSample& s) {
  ReplayFrameRun r;
  r.events = s.events;
  r.impact_valid = s.impact_valid != 0;
  r.impact = Vec2(s.impact_point[0], s.impact_point[1]);
  r.set_point_valid = s.set_point_valid != 0;
  r.set_point = Pose(s.set_point[0], s.set_point[1], s.set_point[2]);
  r.track_id = s.track_id;
  r.time_to_impact = s.time_to_impact;
  return r;
}

void summarise(const std::vector<ReplayFrame>& frames, bool replayed, double t_impact, double lead,
               ReplaySummary& s) {
  for (const ReplayFrame& f : frames) {
    const ReplayFrameRun& r = replayed ? f.replayed : f.original;
    if (!s.detected && (r.events & tracking::kEventThrowDetected) != 0u) {
      s.detected = true;
      s.detection_time = f.time;
    }
    if (!s.first_valid && (r.events & tracking::kEventFirstValidPrediction) != 0u) {
      s.first_valid = true;
      s.first_valid_time = f.time;
    }
    if (!s.impact_event && (r.events & tracking::kEventImpact) != 0u) {
      s.impact_event = true;
      s.impact_event_time = f.time;
    }
    if (r.impact_valid) {
      if (f.time <= t_impact - lead) {
        s.has_lead_prediction = true;
        s.lead_prediction_time = f.time;
        s.lead_prediction = r.impact;
      }
      s.has_final_prediction = true;
      s.final_prediction = r.impact;
    }
    if (r.set_point_valid) {
      s.has_final_set_point = true;
      s.final_set_point = r.set_point;
    }
  }
}

}  // namespace

ReplayResult replay_tracking(const ThrowLog& log, const config::Config& config, double lead_time) {
  // As the tracking stage ran it; its board prior (the set-point, when no fit is recent) is the
  // home pose an episode starts at.
  const std::unique_ptr<tracking::Tracker> tracker = runtime::make_tracker(config);
  // A turn's dart: the planner's turn and the darts in the board as the episode found them.
  if (log.has_start) runtime::restore_throw_start(log.start, *tracker);
  ReplayResult r;
  r.lead_time = lead_time;
  r.frames.reserve(log.frames.size());
  r.replayed_rows.reserve(log.frames.size());
  tracking::TrackerOutput out;
  for (std::size_t i = 0; i < log.frames.size(); ++i) {
    const FrameSample& logged = log.frames[i];
    // The log keeps the frames as the cameras reported them; the tracker takes them in the
    // robot frame, on the engine's clock, as TrackingStage::process does.
    const CameraFrame raw = io::raw_frame(logged);
    CameraFrame frame = raw;
    config.camera.registration.to_robot(frame);
    // The engine reset its tracker inside the episode (the armed engine lost the dart), or at
    // the arm before the first frame: as TrackingStage::process did, before it took the frame's
    // request.
    if ((logged.events & tracking::kEventTrackerReset) != 0u) {
      tracker->reset();
      out = tracking::TrackerOutput{};
    }
    // The frame's request: where the engine expected the board (its set-point) and the rotation
    // it waited at (logs from before them: home).
    if (log.frames_have_request) {
      tracker->set_board_prior(
          Pose(logged.board_prior[0], logged.board_prior[1], logged.board_prior[2]));
      tracker->set_wait_phi(logged.wait_phi);
    }
    (void)tracker->step(frame, log.header.target, out);
    FrameSample again = logged;  // truth fields kept
    runtime::fill_frame_sample(raw, out, again);
    ReplayFrame f;
    f.time = logged.time;
    f.original = run_of(logged);
    f.replayed = run_of(again);
    r.replayed_rows.push_back(again);
    if (r.identical) {
      for (const io::log_schema::Column& c : io::log_schema::frame_columns()) {
        if (std::memcmp(reinterpret_cast<const char*>(&logged) + c.offset,
                        reinterpret_cast<const char*>(&again) + c.offset,
                        io::log_schema::row_bytes(c)) != 0) {
          r.identical = false;
          char b[64];
          std::snprintf(b, sizeof b, "frame %zu (t = %.6f s): ", i, logged.time);
          r.first_difference = b + std::string(c.name);
          break;
        }
      }
    }
    if (f.original.set_point_valid != f.replayed.set_point_valid ||
        f.original.impact_valid != f.replayed.impact_valid) {
      ++r.validity_differences;
    }
    if (f.original.set_point_valid && f.replayed.set_point_valid) {
      const Pose d = f.replayed.set_point - f.original.set_point;
      r.max_set_point_difference = std::max(r.max_set_point_difference, d.head<2>().norm());
      r.max_set_point_angle_difference =
          std::max(r.max_set_point_angle_difference, std::abs(d.z()));
    }
    r.frames.push_back(f);
  }
  // The impact the lead time counts back from: simulation truth, else the original's event,
  // else the last frame.
  double t_impact = log.frames.empty() ? 0.0 : log.frames.back().time;
  ReplaySummary probe;
  summarise(r.frames, false, t_impact, 0.0, probe);
  if (log.has_outcome && log.outcome.has_impact != 0) {
    t_impact = log.outcome.impact_time;
  } else if (probe.impact_event) {
    t_impact = probe.impact_event_time;
  }
  r.impact_reference_time = t_impact;
  summarise(r.frames, false, t_impact, lead_time, r.original);
  summarise(r.frames, true, t_impact, lead_time, r.replayed);
  return r;
}

}  // namespace dartcatch::replay
