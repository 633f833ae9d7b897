#include "io/log/throw_log.hpp"

#include <algorithm>
#include <cstring>

#include "io/log/recorder_params.hpp"

namespace dartcatch::io {

const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::kThrowDetected:
      return "throw_detected";
    case EventKind::kFirstValidPrediction:
      return "first_valid_prediction";
    case EventKind::kBoardSettled:
      return "board_settled";
    case EventKind::kImpact:
      return "impact";
    case EventKind::kFault:
      return "fault";
    case EventKind::kStateChange:
      return "state_change";
    case EventKind::kOther:
      return "other";
  }
  return "unknown";
}

const char* to_string(RecorderState s) {
  switch (s) {
    case RecorderState::kOk:
      return "ok";
    case RecorderState::kWriteFailed:
      return "write failed";
    case RecorderState::kFolderUnusable:
      return "folder unusable";
  }
  return "unknown";
}

void fill_frame_sample(const tracking::CameraFrame& frame, const tracking::TrackerOutput& out,
                       FrameSample& s) {
  s.time = frame.capture_time();
  s.frame_number = frame.frame_number;
  s.capture_time_ns = frame.capture_time_ns;
  s.arrival_time_ns = frame.arrival_time_ns;
  s.marker_count = std::clamp(frame.count, 0, tracking::kMaxFrameMarkers);
  for (std::size_t i = 0; i < static_cast<std::size_t>(tracking::kMaxFrameMarkers); ++i) {
    const tracking::RawMarker& m = frame.markers[i];
    copy_to<3>(s.marker_position[i], m.position);
    s.marker_size[i] = m.size;
    s.marker_residual[i] = m.residual;
    s.marker_id[i] = m.id;
    s.marker_flags[i] = m.flags;
  }
  s.events = out.events;
  s.active_tracks = out.active_tracks;
  s.track_id = out.track_id;
  for (std::size_t i = 0; i < static_cast<std::size_t>(tracking::kNumDartMarkers); ++i) {
    copy_to<3>(s.assigned_position[i], out.markers.position[i]);
    s.assigned_residual[i] = out.markers.residual[i];
    s.assigned_index[i] = out.markers.index[i];
  }
  s.assignment_cost = out.markers.cost;
  s.assignment_status = static_cast<std::uint8_t>(out.assignment);
  s.observer_status = static_cast<std::uint8_t>(out.observer);
  s.stage = static_cast<std::uint8_t>(out.stage);
  s.throw_state = static_cast<std::uint8_t>(out.throw_state);
  copy_to<model::kDartStateDim>(s.state, out.state);
  for (int r = 0; r < model::kDartStateDim; ++r) {
    for (int c = 0; c < model::kDartStateDim; ++c) {
      s.covariance[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = out.covariance(r, c);
    }
  }
  s.impact_status = static_cast<std::uint8_t>(out.impact_status);
  s.impact_valid = out.impact_valid ? 1 : 0;
  s.impact_point = {out.impact.new_impact.x(), out.impact.new_impact.y()};
  s.time_to_impact = out.impact.new_time_to_impact;
  copy_to<model::kDartStateDim>(s.impact_state, out.impact.new_impact_state);
  s.flight_time_estimate = out.impact.flight_time_estimate;
  s.impact_steps = out.impact.steps;
  s.plan_status = static_cast<std::uint8_t>(out.plan_status);
  s.plan_clipped = out.plan.clipped ? 1 : 0;
  s.set_point_valid = out.set_point_valid ? 1 : 0;
  copy_to<3>(s.set_point, out.plan.new_set_point);
  s.phi_p = out.plan.phi_p;
}

void fill_frame_truth(const model::DartState& z, std::uint8_t phase, FrameSample& s) {
  s.has_truth = 1;
  s.true_phase = phase;
  copy_to<model::kDartStateDim>(s.true_state, z);
}

EventSample make_event(double time, EventKind kind, const char* text) {
  EventSample e;
  e.time = time;
  e.kind = static_cast<std::uint8_t>(kind);
  if (text != nullptr) {
    std::size_t n = 0;
    while (n + 1 < e.text.size() && text[n] != '\0') {
      e.text[n] = text[n];
      ++n;
    }
    e.text[n] = '\0';
  }
  return e;
}

tracking::CameraFrame raw_frame(const FrameSample& s) {
  tracking::CameraFrame f;
  f.frame_number = s.frame_number;
  f.capture_time_ns = s.capture_time_ns;
  f.arrival_time_ns = s.arrival_time_ns;
  f.count = std::clamp(s.marker_count, 0, tracking::kMaxFrameMarkers);
  for (std::size_t i = 0; i < static_cast<std::size_t>(tracking::kMaxFrameMarkers); ++i) {
    tracking::RawMarker& m = f.markers[i];
    m.position = Vec3(s.marker_position[i][0], s.marker_position[i][1], s.marker_position[i][2]);
    m.size = s.marker_size[i];
    m.residual = s.marker_residual[i];
    m.id = s.marker_id[i];
    m.flags = s.marker_flags[i];
  }
  return f;
}

tracking::TrackerOutput tracker_output(const FrameSample& s) {
  tracking::TrackerOutput o;
  o.frame_number = s.frame_number;
  o.capture_time_ns = s.capture_time_ns;
  o.arrival_time_ns = s.arrival_time_ns;
  o.events = s.events;
  o.active_tracks = s.active_tracks;
  o.track_id = s.track_id;
  for (std::size_t i = 0; i < static_cast<std::size_t>(tracking::kNumDartMarkers); ++i) {
    const Array3& p = s.assigned_position[i];
    o.markers.position[i] = Vec3(p[0], p[1], p[2]);
    o.markers.residual[i] = s.assigned_residual[i];
    o.markers.index[i] = s.assigned_index[i];
  }
  o.markers.cost = s.assignment_cost;
  o.assignment = static_cast<tracking::AssignmentStatus>(s.assignment_status);
  o.observer = static_cast<tracking::ObserverStatus>(s.observer_status);
  o.stage = static_cast<model::FlightStage>(s.stage);
  o.throw_state = static_cast<tracking::ThrowState>(s.throw_state);
  for (int r = 0; r < model::kDartStateDim; ++r) {
    o.state[r] = s.state[static_cast<std::size_t>(r)];
    o.impact.new_impact_state[r] = s.impact_state[static_cast<std::size_t>(r)];
    for (int c = 0; c < model::kDartStateDim; ++c) {
      o.covariance(r, c) = s.covariance[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    }
  }
  o.impact_status = static_cast<tracking::ImpactStatus>(s.impact_status);
  o.impact_valid = s.impact_valid != 0;
  o.impact.new_impact = Vec2(s.impact_point[0], s.impact_point[1]);
  o.impact.new_time_to_impact = s.time_to_impact;
  o.impact.flight_time_estimate = s.flight_time_estimate;
  o.impact.steps = s.impact_steps;
  o.impact.valid = o.impact_valid;
  o.plan_status = static_cast<tracking::PlanStatus>(s.plan_status);
  o.plan.clipped = s.plan_clipped != 0;
  o.plan.new_set_point = Pose(s.set_point[0], s.set_point[1], s.set_point[2]);
  o.plan.phi_p = s.phi_p;
  o.set_point_valid = s.set_point_valid != 0;
  return o;
}

std::string software_version() {
  std::string v = DARTCATCH_VERSION;
#ifdef DARTCATCH_GIT_DESCRIBE
  const std::string git = DARTCATCH_GIT_DESCRIBE;
  if (!git.empty()) v += " (git " + git + ")";
#endif
  return v;
}

RecorderParams parse_recorder_params(const ConfigNode& node) {
  RecorderParams p;
  const ConfigNode rings = node.child("rings");
  p.cycle_ring = static_cast<int>(rings.integer("cycles", 16, 1 << 22));
  p.frame_ring = static_cast<int>(rings.integer("frames", 16, 1 << 20));
  p.event_ring = static_cast<int>(rings.integer("events", 16, 1 << 20));
  rings.reject_unknown_keys();
  const ConfigNode file = node.child("file");
  p.chunk_rows = static_cast<int>(file.integer("chunk_rows", 16, 1 << 16));
  p.compression = static_cast<int>(file.integer("compression", 0, 9));
  p.fsync = file.boolean("fsync");
  file.reject_unknown_keys();
  p.drain_period = node.number("drain_period", 1e-4, 0.1, "s");
  const ConfigNode replay = node.child("replay");
  p.replay_lead_time = replay.number("prediction_lead_time", 0.0, 2.0, "s");
  replay.reject_unknown_keys();
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::io
