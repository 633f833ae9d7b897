// Conversions between the tracker's types and the flight recorder's frame rows (log_samples.hpp).

#include "runtime/log_samples.hpp"

#include <algorithm>

namespace dartcatch::runtime {

static_assert(io::kLogDartMarkers == tracking::kNumDartMarkers);
static_assert(io::kLogMaxStuckDarts == tracking::kMaxStuckDarts);

void fill_throw_start(bool turn,
                      const std::array<tracking::StuckDart, tracking::kMaxStuckDarts>& stuck,
                      int stuck_darts, io::ThrowStart& start) {
  start.turn = turn ? 1 : 0;
  start.stuck_darts = static_cast<std::uint8_t>(std::clamp(stuck_darts, 0, io::kLogMaxStuckDarts));
  for (std::size_t i = 0; i < start.stuck_darts; ++i) {
    io::LoggedStuckDart& d = start.stuck[i];
    for (std::size_t m = 0; m < 3; ++m) {
      for (std::size_t k = 0; k < 3; ++k) {
        d.markers[3 * m + k] = stuck[i].markers[m][static_cast<Eigen::Index>(k)];
      }
    }
    d.last_seen = stuck[i].last_seen;
    d.sightings = stuck[i].sightings;
  }
}

void restore_throw_start(const io::ThrowStart& start, tracking::Tracker& tracker) {
  tracker.set_turn(start.turn != 0);
  std::array<tracking::StuckDart, tracking::kMaxStuckDarts> stuck{};
  const int n = std::min<int>(start.stuck_darts, tracking::kMaxStuckDarts);
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    const io::LoggedStuckDart& d = start.stuck[i];
    for (std::size_t m = 0; m < 3; ++m) {
      stuck[i].markers[m] = Vec3(d.markers[3 * m], d.markers[3 * m + 1], d.markers[3 * m + 2]);
    }
    stuck[i].last_seen = d.last_seen;
    stuck[i].sightings = d.sightings;
  }
  tracker.restore_stuck_darts(stuck, n);
}

void fill_frame_sample(const CameraFrame& frame, const tracking::TrackerOutput& out,
                       io::FrameSample& s) {
  s.time = frame.capture_time();
  s.frame_number = frame.frame_number;
  s.capture_time_ns = frame.capture_time_ns;
  s.arrival_time_ns = frame.arrival_time_ns;
  s.marker_count = std::clamp(frame.count, 0, kMaxFrameMarkers);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kMaxFrameMarkers); ++i) {
    const RawMarker& m = frame.markers[i];
    io::copy_to<3>(s.marker_position[i], m.position);
    s.marker_size[i] = m.size;
    s.marker_residual[i] = m.residual;
    s.marker_id[i] = m.id;
    s.marker_flags[i] = m.flags;
  }
  s.events = out.events;
  s.active_tracks = out.active_tracks;
  s.track_id = out.track_id;
  for (std::size_t i = 0; i < static_cast<std::size_t>(tracking::kNumDartMarkers); ++i) {
    io::copy_to<3>(s.assigned_position[i], out.markers.position[i]);
    s.assigned_residual[i] = out.markers.residual[i];
    s.assigned_index[i] = out.markers.index[i];
  }
  s.assignment_cost = out.markers.cost;
  s.assignment_status = static_cast<std::uint8_t>(out.assignment);
  s.observer_status = static_cast<std::uint8_t>(out.observer);
  s.stage = static_cast<std::uint8_t>(out.stage);
  s.throw_state = static_cast<std::uint8_t>(out.throw_state);
  io::copy_to<model::kDartStateDim>(s.state, out.state);
  for (int r = 0; r < model::kDartStateDim; ++r) {
    for (int c = 0; c < model::kDartStateDim; ++c) {
      s.covariance[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = out.covariance(r, c);
    }
  }
  s.impact_status = static_cast<std::uint8_t>(out.impact_status);
  s.impact_valid = out.impact_valid ? 1 : 0;
  s.impact_point = {out.impact.new_impact.x(), out.impact.new_impact.y()};
  s.time_to_impact = out.impact.new_time_to_impact;
  io::copy_to<model::kDartStateDim>(s.impact_state, out.impact.new_impact_state);
  s.flight_time_estimate = out.impact.flight_time_estimate;
  s.impact_steps = out.impact.steps;
  s.plan_status = static_cast<std::uint8_t>(out.plan_status);
  s.plan_clipped = out.plan.clipped ? 1 : 0;
  s.set_point_valid = out.set_point_valid ? 1 : 0;
  io::copy_to<3>(s.set_point, out.plan.new_set_point);
  s.phi_p = out.plan.phi_p;
  s.board_status = static_cast<std::uint8_t>(out.board.status);
  s.board_markers = out.board.markers;
  io::copy_to<3>(s.board_pose, out.board.planar);
  s.board_face_z = out.board.face_z;
  io::copy_to<3>(s.board_normal, Vec3(out.board.rotation.col(2)));
  s.board_rms = out.board.rms;
  for (std::size_t k = 0; k < 3; ++k)
    s.board_prior[k] = out.board_prior[static_cast<Eigen::Index>(k)];
  s.wait_phi = out.wait_phi;
}

tracking::TrackerOutput tracker_output(const io::FrameSample& s) {
  tracking::TrackerOutput o;
  o.frame_number = s.frame_number;
  o.capture_time_ns = s.capture_time_ns;
  o.arrival_time_ns = s.arrival_time_ns;
  o.events = s.events;
  o.active_tracks = s.active_tracks;
  o.track_id = s.track_id;
  for (std::size_t i = 0; i < static_cast<std::size_t>(tracking::kNumDartMarkers); ++i) {
    const io::Array3& p = s.assigned_position[i];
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
  o.board.status = static_cast<tracking::BoardPoseStatus>(s.board_status);
  o.board.capture_time_ns = s.capture_time_ns;
  o.board.markers = s.board_markers;
  o.board.planar = Pose(s.board_pose[0], s.board_pose[1], s.board_pose[2]);
  o.board.face_z = s.board_face_z;
  o.board.translation = Vec3(s.board_pose[0], s.board_pose[1], s.board_face_z);
  o.board.rms = s.board_rms;
  o.board_prior = Pose(s.board_prior[0], s.board_prior[1], s.board_prior[2]);
  o.wait_phi = s.wait_phi;
  return o;
}

}  // namespace dartcatch::runtime
