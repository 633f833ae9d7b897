#include "tracking/tracker.hpp"

#include <stdexcept>

namespace dartcatch::tracking {

Tracker::Tracker(const ObserverParams& observer, const model::DartParams& dart,
                 const model::BoardParams& board, const model::RobotParams& robot,
                 const ImpactPredictorParams& impact, const RotationPlannerParams& rotation)
    : params_(observer),
      model_(dart),
      assignment_(observer.assignment, MarkerGeometry{dart.l_B, dart.l_S}),
      predictor_(dart, board, impact),
      planner_(rotation, board, robot, dart.body),
      board_(observer.board, board),
      stuck_(observer.stuck, dart),
      configured_face_z_(board.surface_z),
      tracks_{Track(observer.ekf, model_, observer.throw_detection),
              Track(observer.ekf, model_, observer.throw_detection),
              Track(observer.ekf, model_, observer.throw_detection),
              Track(observer.ekf, model_, observer.throw_detection)} {
  if (observer.tracker.max_tracks < 1 || observer.tracker.max_tracks > kMaxTracks) {
    throw std::invalid_argument("Tracker: tracker.max_tracks must lie in [1, 4]");
  }
}

void Tracker::reset() {
  for (Track& t : tracks_) {
    t.active = false;
    t.observer.reset();
    t.detector.reset();
  }
  primary_ = -1;
  next_id_ = 0;  // as freshly built: a log that starts here replays bit for bit
  reset_pending_ = true;
  planner_.reset();
  board_.reset();
  predictor_.set_surface_z(configured_face_z_);
  last_impact_ = Vec2::Zero();
}

void Tracker::drop(Track& t, TrackerOutput& out) {
  t.active = false;
  t.observer.reset();
  t.detector.reset();
  out.events |= kEventTrackLost;
}

BoardFrame Tracker::board_frame_now(const BoardPose& seen) const {
  if (seen.valid()) return BoardFrame{seen.rotation, seen.translation};
  return board_frame(board_prior_, predictor_.surface_z());
}

void Tracker::settle_stuck_darts(const BoardFrame& board, double t, bool now) {
  const double face_radius = planner_.board().params().face_radius;
  for (int i = 0; i < params_.tracker.max_tracks; ++i) {
    Track& tr = tracks_[static_cast<std::size_t>(i)];
    if (!tr.active || i == primary_) continue;
    if (!stuck_.in_board(tr.observer.state(), board, face_radius)) {
      tr.in_board_since = -1.0;
      continue;
    }
    if (tr.in_board_since < 0.0) tr.in_board_since = t;
    if (now || t - tr.in_board_since >= stuck_.params().settle_time) {
      if (!stuck_.add(tr.observer.state(), board, t)) continue;
      tr.active = false;  // its markers are the stuck dart's from now on
      tr.observer.reset();
      tr.detector.reset();
    }
  }
}

void Tracker::report_stuck_darts(TrackerOutput& out, PlanInput& plan) const {
  out.stuck_darts = plan.stuck_count = stuck_.count();
  for (int i = 0; i < stuck_.count(); ++i) {
    out.stuck[static_cast<std::size_t>(i)] = plan.stuck[static_cast<std::size_t>(i)] =
        stuck_.dart(i).pose;
  }
}

TrackerStatus Tracker::step(const CameraFrame& frame, const model::TargetArea& target,
                            TrackerOutput& out) {
  out.frame_number = frame.frame_number;
  out.capture_time_ns = frame.capture_time_ns;
  out.arrival_time_ns = frame.arrival_time_ns;
  out.events = reset_pending_ ? kEventTrackerReset : 0u;
  reset_pending_ = false;
  out.impact_valid = false;
  out.set_point_valid = false;
  out.impact_status = ImpactStatus::kNotAirborne;
  out.plan_status = PlanStatus::kInvalidInput;
  out.target_blocked = false;
  const double t = frame.capture_time();
  const int max_tracks = params_.tracker.max_tracks;

  // --- the board first: its markers are no dart's --------------------------------------------
  out.board = board_.step(frame, board_prior_);
  out.board_prior = board_prior_;
  out.wait_phi = planner_.wait_set();
  MarkerMask claimed = out.board.claimed;
  if (seen_face_ && out.board.valid()) {
    // The seen face plane n·(p − t) = 0 at the last predicted impact point (x, y).
    const Vec3 n = out.board.rotation.col(2);
    const Vec2 d = last_impact_ - out.board.translation.head<2>();
    if (std::abs(n.z()) > 0.5) {
      predictor_.set_surface_z(out.board.face_z - (n.x() * d.x() + n.y() * d.y()) / n.z());
    }
  }
  // --- then the darts in the board: their markers are not the flying dart's ----------------
  const BoardFrame seen_board = board_frame_now(out.board);
  if (stuck_.count() > 0) stuck_.claim(frame, seen_board, t, claimed);

  // --- existing tracks: predict, assign with prior, update, detect (primary first) ---------
  for (int k = -1; k < max_tracks; ++k) {
    const int i = k < 0 ? primary_ : k;
    if (i < 0 || (k >= 0 && i == primary_)) continue;
    Track& tr = tracks_[static_cast<std::size_t>(i)];
    if (!tr.active) continue;
    tr.status = tr.observer.predict(t);  // (A), (B)
    if (tr.status == ObserverStatus::kTimeReversed) {
      out.events |= kEventFrameRejected;
      continue;
    }
    if (tr.status == ObserverStatus::kGap || tr.status == ObserverStatus::kDiverged) {
      if (i == primary_) primary_ = -1;
      drop(tr, out);
      continue;
    }
    // Sect. 6.3 with prior, between (B) and (C).
    tr.assignment = assignment_.track(frame, claimed, tr.observer.predicted_markers(),
                                      tr.observer.position(), tr.markers);
    if (tr.assignment != AssignmentStatus::kNone) {
      for (int s = 0; s < kNumDartMarkers; ++s) {
        if (tr.markers.present(s)) {
          claimed.set(static_cast<std::size_t>(tr.markers.index[static_cast<std::size_t>(s)]));
        }
      }
      tr.status = tr.observer.update(tr.markers);  // (C), (D)
      tr.rejections = tr.status == ObserverStatus::kRejected ? tr.rejections + 1 : 0;
      if (tr.status == ObserverStatus::kRejected) {
        out.events |= kEventUpdateRejected;
        const int restart = params_.tracker.restart_after_rejections;
        if (i == primary_ && restart > 0 && tr.rejections >= restart &&
            tr.assignment == AssignmentStatus::kComplete) {
          // The airborne filter contradicts the markers frame after frame: start it again
          // from this triple (Eq. 6.39) rather than dropping the thrown dart after T_lost.
          tr.observer.restart_airborne(tr.markers, t);
          tr.status = tr.observer.predict(t);  // Δt = 0: ŷ only
          if (tr.status == ObserverStatus::kOk) tr.status = tr.observer.update(tr.markers);
          tr.rejections = 0;
          out.events |= kEventFilterRestarted;
        }
      }
      if (tr.status == ObserverStatus::kDiverged) {
        if (i == primary_) primary_ = -1;
        drop(tr, out);
        continue;
      }
      if (tr.status == ObserverStatus::kOk) tr.last_seen = t;
    }
    if (t - tr.last_seen > params_.assignment.lost_time) {  // T_lost
      if (i == primary_) primary_ = -1;
      drop(tr, out);
      continue;
    }
    const ThrowEvent ev = tr.detector.step(tr.observer.position(), tr.observer.velocity(),
                                           predictor_.event(tr.observer.state()));
    if (ev == ThrowEvent::kThrowDetected && primary_ < 0) {
      tr.observer.switch_to_airborne();  // Eq. 6.39
      primary_ = i;
      settle_stuck_darts(seen_board, t, true);  // the darts resting in the board stay claimed
      tr.had_valid_prediction = false;
      planner_.reset();
      out.events |= kEventThrowDetected;
      for (int j = 0; j < kMaxTracks; ++j) {  // follow only the thrown dart from now on
        if (j != i && tracks_[static_cast<std::size_t>(j)].active) {
          tracks_[static_cast<std::size_t>(j)].active = false;
        }
      }
    } else if (ev == ThrowEvent::kImpact && i == primary_) {
      out.events |= kEventImpact;
    }
  }

  if (primary_ < 0) settle_stuck_darts(seen_board, t, false);

  // --- acquisition (Sect. 6.3 without prior) of darts nobody tracks, before a throw ---------
  if (primary_ < 0) {
    std::array<AssignedMarkers, kMaxDartsPerFrame> found{};
    const int n = assignment_.acquire(frame, claimed, found);
    for (int d = 0; d < n; ++d) {
      const Vec3 c = found[static_cast<std::size_t>(d)].centroid();
      bool known = false;
      int free_slot = -1;
      for (int i = 0; i < max_tracks; ++i) {
        const Track& tr = tracks_[static_cast<std::size_t>(i)];
        if (!tr.active) {
          if (free_slot < 0) free_slot = i;
          continue;
        }
        known =
            known ||
            ((tr.observer.position() - c).cwiseAbs().array() < params_.assignment.search_box).all();
      }
      if (known || free_slot < 0) continue;
      Track& tr = tracks_[static_cast<std::size_t>(free_slot)];
      tr.active = true;
      tr.id = next_id_++;
      tr.last_seen = t;
      tr.had_valid_prediction = false;
      tr.rejections = 0;
      tr.in_board_since = -1.0;
      tr.markers = found[static_cast<std::size_t>(d)];
      tr.assignment = AssignmentStatus::kComplete;
      tr.detector.reset();
      tr.observer.initialise(tr.markers, t);  // Eq. 6.30
      tr.status = tr.observer.predict(t);     // Δt = 0: ŷ only
      if (tr.status == ObserverStatus::kOk) tr.status = tr.observer.update(tr.markers);
      if (tr.status == ObserverStatus::kDiverged) {
        tr.active = false;
        continue;
      }
      (void)tr.detector.step(tr.observer.position(), tr.observer.velocity(),
                             predictor_.event(tr.observer.state()));
      out.events |= kEventTrackStarted;
    }
  }

  // --- the reported track -----------------------------------------------------------------
  int report = primary_;
  if (report < 0) {
    double best_speed = -1.0;
    for (int i = 0; i < max_tracks; ++i) {
      const Track& tr = tracks_[static_cast<std::size_t>(i)];
      if (!tr.active) continue;
      const double v = tr.observer.velocity().norm();
      if (v > best_speed) {
        best_speed = v;
        report = i;
      }
    }
  }
  PlanInput pin;
  pin.target = target;
  report_stuck_darts(out, pin);
  if (primary_ < 0 && pin.stuck_count > 0) out.target_blocked = !planner_.area_free(pin);
  out.active_tracks = 0;
  for (int i = 0; i < max_tracks; ++i)
    out.active_tracks += tracks_[static_cast<std::size_t>(i)].active ? 1 : 0;
  if (report < 0) {
    out.track_id = -1;
    out.markers.clear();
    out.assignment = AssignmentStatus::kNone;
    out.observer = ObserverStatus::kNotInitialised;
    out.throw_state = ThrowState::kHandHeld;
    out.stage = model::FlightStage::kHandHeld;
    out.nis = 0.0;
    out.rejected_updates = 0;
    return TrackerStatus::kNoDart;
  }
  Track& tr = tracks_[static_cast<std::size_t>(report)];
  out.track_id = tr.id;
  out.markers = tr.markers;
  out.assignment = tr.assignment;
  out.observer = tr.status;
  out.state = tr.observer.state();
  out.covariance = tr.observer.covariance();
  out.stage = tr.observer.stage();
  out.throw_state = tr.detector.state();
  out.nis = tr.observer.last_nis();
  out.rejected_updates = tr.observer.rejected_updates();
  if (report != primary_) return TrackerStatus::kHandHeld;

  // --- impact prediction (Sect. 6.5) and rotation planning (Sect. 6.6) ----------------------
  ImpactInput in;
  in.current_state = tr.observer.state();
  in.current_stage = tr.observer.stage();
  in.switch_position = tr.detector.switch_position();
  out.impact_status = predictor_.predict(in, out.impact);
  out.impact_valid = out.impact_status == ImpactStatus::kOk;
  if (out.impact_valid) {
    last_impact_ = out.impact.new_impact;
    if (!tr.had_valid_prediction) out.events |= kEventFirstValidPrediction;
    tr.had_valid_prediction = true;
    pin.predicted_impact = out.impact.new_impact;
    pin.incoming_axis = model::DartModel::axis(out.impact.new_impact_state);
    pin.incoming_velocity = out.impact.new_impact_state.segment<3>(model::kVelX);
    pin.time_to_impact = out.impact.new_time_to_impact;
    out.plan_status = planner_.plan(pin, out.plan);
    out.set_point_valid = out.plan_status != PlanStatus::kInvalidInput;
    out.target_blocked = out.plan.blocked;
  }
  if (out.has(kEventImpact)) {  // release the track: the dart in the board is re-acquired later
    tr.active = false;
    tr.observer.reset();
    tr.detector.reset();
    primary_ = -1;
  }
  return TrackerStatus::kAirborne;
}

}  // namespace dartcatch::tracking
