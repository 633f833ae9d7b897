#include "runtime/catch_stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace dartcatch::runtime {

// ---- tracking ---------------------------------------------------------------------------------

std::unique_ptr<tracking::Tracker> make_tracker(const config::Config& c) {
  auto t = std::make_unique<tracking::Tracker>(c.observer, c.dart, c.board, c.robot, c.impact,
                                               c.rotation);
  t->use_seen_face(c.runtime.outer_loop.enabled);
  t->set_board_prior(c.runtime.home);
  return t;
}

TrackingStage::TrackingStage(const config::Config& c)
    : tracker_(make_tracker(c)), registration_(c.camera.registration) {}

void TrackingStage::reset() {
  tracker_->reset();
  tracker_->forget_stuck_darts();
  msg_ = TrackingMessage{};
  out_ = tracking::TrackerOutput{};
}

const TrackingMessage& TrackingStage::process(const CameraFrame& frame,
                                              const TrackingRequest& req) {
  // As freshly built but for the darts in the board, which the start holds: a log from here
  // replays exactly (replay::replay_tracking restores them).
  reset_applied_ = req.reset_count != reset_seen_;
  if (reset_applied_) {
    reset_seen_ = req.reset_count;
    tracker_->reset();
    out_ = tracking::TrackerOutput{};
    const tracking::StuckDarts& stuck = tracker_->stuck_darts();
    start_.turn = req.turn;
    start_.stuck_darts = stuck.count();
    for (int i = 0; i < stuck.count(); ++i)
      start_.stuck[static_cast<std::size_t>(i)] = stuck.dart(i);
  }
  const double t0 = thread_cpu_seconds();
  // Into the robot frame and onto the engine's clock (camera.yaml extrinsic, clock_offset); the
  // frame as it came while that is the identity (no copy per frame).
  const CameraFrame* registered = &frame;
  if (!registration_.identity()) {
    frame_ = frame;
    registration_.to_robot(frame_);
    registered = &frame_;
  }
  tracker_->set_board_prior(req.board_prior);
  tracker_->set_turn(req.turn);
  tracker_->set_wait_phi(req.wait_phi);
  const tracking::TrackerStatus status = tracker_->step(*registered, req.target, out_);
  msg_.compute_seconds = thread_cpu_seconds() - t0;
  msg_.take(status, out_);
  if (status != tracking::TrackerStatus::kNoDart) {
    const model::MarkerVector y = tracker_->model().markers(out_.state);
    for (int m = 0; m < 3; ++m)
      msg_.dart_markers[static_cast<std::size_t>(m)] = y.segment<3>(3 * m);
  }
  // On the seen board (seen_impact.hpp): R^T (p − t) of a point p the cameras see.
  const tracking::BoardPose& b = out_.board;
  auto on_board = [&b](const Vec3& p) -> Vec2 {
    return (b.rotation.transpose() * (p - b.translation)).head<2>();
  };
  msg_.impact_on_board_valid = b.valid() && out_.impact_valid;
  if (msg_.impact_on_board_valid) {
    const double z = tracker_->predictor().surface_z();
    msg_.impact_on_board =
        on_board(Vec3(out_.impact.new_impact.x(), out_.impact.new_impact.y(), z));
  }
  msg_.tip_on_board_valid = b.valid() && status == tracking::TrackerStatus::kHandHeld &&
                            out_.observer == tracking::ObserverStatus::kOk;
  if (msg_.tip_on_board_valid) msg_.tip_on_board = on_board(tracker_->model().tip(out_.state));
  return msg_;
}

void TrackingMessage::take(tracking::TrackerStatus tracker_status,
                           const tracking::TrackerOutput& out) {
  ++frames;
  arrival_ns = out.arrival_time_ns;
  capture_ns = out.capture_time_ns;
  status = tracker_status;
  events = out.events;
  if (out.has(tracking::kEventThrowDetected)) ++throws_detected;
  if (out.has(tracking::kEventImpact)) ++impacts;
  set_point_valid = out.set_point_valid;
  if (out.set_point_valid) set_point = out.plan.new_set_point;
  impact_valid = out.impact_valid;
  if (out.impact_valid) {
    predicted_impact = out.impact.new_impact;
    time_to_impact = out.impact.new_time_to_impact;
    predicted_impact_time =
        1e-9 * static_cast<double>(out.capture_time_ns) + out.impact.new_time_to_impact;
  }
  dart_airborne = tracker_status == tracking::TrackerStatus::kAirborne;
  state = out.state;
  board.take(out.board);
  stuck_darts = out.stuck_darts;
  stuck = out.stuck;
  target_blocked = out.target_blocked;
}

void SeenBoard::take(const tracking::BoardPose& b) {
  if (!b.valid()) return;
  ++fits;
  capture_ns = b.capture_time_ns;
  pose = b.planar;
  face_z = b.face_z;
  markers = b.markers;
  rms = b.rms;
}

std::unique_ptr<PreparedTuning> prepare_tuning(const config::Config& in_force,
                                               const config::Config& tuned) {
  auto p = std::make_unique<PreparedTuning>();
  p->config = in_force;
  p->config.motion = tuned.motion;
  p->config.shaper = tuned.shaper;
  p->config.rotation = tuned.rotation;
  p->config.observer = tuned.observer;
  const config::Config& c = p->config;
  if (c.motion.sample_time != in_force.motion.sample_time ||
      c.shaper.sample_time != in_force.shaper.sample_time) {
    throw std::invalid_argument("tuning: the sample time cannot change while the engine runs");
  }
  motion::validate_motion_params(c.motion);
  p->jerk = motion::make_jerk_filter_coefficients(c.motion);
  p->shaper = motion::InputShaper::prepare(c.shaper);
  p->correction = correction_limits(c.motion, p->shaper.design);
  // A Tracker is not assignable (its tracks hold references to its model): a new one.
  p->tracker = make_tracker(c);
  return p;
}

void TrackingStage::apply_tuning(PreparedTuning& tuning) {
  if (!tuning.tracker) return;
  tracker_.swap(tuning.tracker);
  out_ = tracking::TrackerOutput{};
}

// ---- control ----------------------------------------------------------------------------------

ControlStage::ControlStage(const config::Config& c)
    : chain_(c),
      outer_(c.runtime.outer_loop),
      supervisor_(c.runtime),
      master_(c.drives.encoder_counts),
      master_counts_(c.drives.encoder_counts),
      home_(c.runtime.home),
      homing_(c.runtime.homing_motor_angles),
      motion_params_(c.motion),
      rotation_(c.rotation),
      robot_phi_(c.robot.workspace_phi),
      dart_mass_(c.dart.body.mass) {
  if (!chain_.controller().robot().within_workspace(home_)) {
    throw std::invalid_argument("runtime.yaml: home lies outside robot.yaml's workspace");
  }
}

void ControlStage::rest_at(const Pose& pose) {
  chain_.rest_at(pose);
  shaping_chosen_ = false;
}

void ControlStage::choose_shaping(CatchState s, const SupervisorOutput& so,
                                  const TrackingMessage& tracking, double t) {
  const motion::InputShaper& shaper = chain_.shaper();
  const double margin = shaper.params().deadline_margin;
  if (s != CatchState::kCatching) {
    if (!chain_.shaper_bypassed()) shaping_chosen_ = false;
    return;
  }
  if (shaping_chosen_ || margin < 0.0 || !rec_.new_tracking || !tracking.set_point_valid) return;
  shaping_chosen_ = true;
  if (!shaper.at_rest()) return;
  const double move =
      motion::rest_to_rest_time(motion_params_, chain_.generator().output().position, so.target);
  if (t + move + shaper.duration() + margin > tracking.predicted_impact_time) {
    chain_.bypass_shaper();
  }
}

void ControlStage::freeze_late_corrections(CatchState s, const SupervisorOutput& so,
                                           const TrackingMessage& tracking, double t) {
  const double lead = chain_.shaper().params().correction_lead;
  if (lead < 0.0 || s != CatchState::kCatching || !tracking.impact_valid ||
      chain_.shaped_move_frozen()) {
    return;
  }
  // Only a move that has arrived (the generator within runtime.yaml's settle tolerances of the
  // target): a move still on its way, or a target still jumping, is left to the shaper, which
  // takes a large change at the generator's full limits.
  const Pose gap = so.target - chain_.step().otg.position;
  if (gap.head<2>().norm() > supervisor_.params().settle_tolerance ||
      std::abs(gap.z()) > supervisor_.params().settle_angle_tolerance) {
    return;
  }
  if (tracking.predicted_impact_time - t <= chain_.shaper().duration() + lead) {
    chain_.freeze_shaped_move(so.target);
  }
}

void ControlStage::reset(const cia402::TxArray& tx, CatchState state, bool fresh) {
  master_ = DriveMaster(master_counts_);
  master_.feedback(tx);
  rec_ = ControlRecord{};
  rec_.state = state;
  homed_ = fresh;
  home_on_encoders();
  supervisor_.force_state(state);
  ++request_.reset_count;
  last_frames_ = 0;
  last_board_fits_ = 0;
  outer_.reset();
  last_detected_ = last_impacts_ = 0;
  last_frame_time_ = -1.0;
  cycles_without_drive_data_ = 0;
  payload_darts_ = 0;
  chain_.controller().set_payload(0.0);
  last_state_ = state;
}

void ControlStage::home_on_encoders() {
  // Homing: at home, or where the encoders' reference at home puts the board (runtime.yaml).
  const Pose at = chain_.home(home_, homing_, master_.motor_angle());
  rest_at(at);
  rec_.control.pose = at;
  rec_.otg.position = rec_.shaped.position = at;
}

CommandResult::Kind ControlStage::command(OperatorCommand c, const model::TargetArea& target,
                                          const char** why) {
  if (c == OperatorCommand::kArm) wait_darts_ = payload_darts_;
  const CommandResult::Kind k = supervisor_.command(c, target, why, desired_wait_phi());
  request_.wait_phi = supervisor_.output().wait_phi;
  if (k != CommandResult::Kind::kRefused && supervisor_.target_set()) {
    request_.target = supervisor_.target();
  }
  if (c == OperatorCommand::kResetFault && k != CommandResult::Kind::kRefused) {
    master_.request_fault_reset();
  }
  // Enabling acknowledges a drive fault first (e.g. the communication fault 0x8130 a drive bus
  // peer gives its drives when a new engine session takes over): fault → switch on disabled →
  // the enable sequence. Enable is the operator's deliberate act.
  if (c == OperatorCommand::kEnable && k != CommandResult::Kind::kRefused && master_.any_fault()) {
    master_.request_fault_reset();
  }
  return k;
}

const ControlRecord& ControlStage::step(double t, const cia402::TxArray& tx, bool fresh,
                                        const TrackingMessage& tracking, int consecutive_overruns,
                                        bool operator_silent) {
  if (fresh) {
    master_.feedback(tx);
    cycles_without_drive_data_ = 0;
    if (!homed_) {  // the drives' first answer: the homing reads their encoders now
      homed_ = true;
      home_on_encoders();
    }
  } else {
    ++cycles_without_drive_data_;
  }

  // The newest tracking result, as events of this cycle.
  SupervisorInput in;
  in.time = t;
  rec_.new_tracking = tracking.frames != last_frames_;
  if (rec_.new_tracking) {
    last_frames_ = tracking.frames;
    last_frame_time_ = 1e-9 * static_cast<double>(tracking.arrival_ns);
    in.frame_processed = true;
    in.tracker_status = tracking.status;
    if (tracking.throws_detected != last_detected_)
      in.tracker_events |= tracking::kEventThrowDetected;
    if (tracking.impacts != last_impacts_) in.tracker_events |= tracking::kEventImpact;
    last_detected_ = tracking.throws_detected;
    last_impacts_ = tracking.impacts;
    in.set_point_valid = tracking.set_point_valid;
    in.set_point = tracking.set_point;
    if (tracking.stuck_darts != payload_darts_) {  // the darts in the board weigh on it
      payload_darts_ = tracking.stuck_darts;
      chain_.controller().set_payload(payload_darts_ * dart_mass_);
    }
    in.predicted_impact_time = tracking.predicted_impact_time;
  }
  in.last_frame_time = last_frame_time_;
  const CatchState before = supervisor_.state();
  if (payload_darts_ > wait_darts_ || before == CatchState::kReturning ||
      before == CatchState::kDisabled) {
    wait_darts_ = payload_darts_;
  }
  in.wait_phi = desired_wait_phi();
  in.drives_enabled = master_.all_enabled();
  in.drive_fault = master_.any_fault();
  in.drive_fault_axis = master_.first_fault_axis();
  in.cycles_without_drive_data = cycles_without_drive_data_;
  in.consecutive_overruns = consecutive_overruns;
  in.operator_silent = operator_silent;
  control::Controller& controller = chain_.controller();
  in.control_mode = controller.mode();
  in.control_reason = controller.fault();
  // The supervisor works in the planner's frame, the board's as the cameras see it: the
  // measured pose without the outer loop's offset.
  in.pose = rec_.control.pose - outer_.offset();
  in.velocity = rec_.control.velocity;
  in.setpoint_at_rest = rec_.setpoint_at_rest;

  const SupervisorOutput& so = supervisor_.step(in);
  if (so.reset_tracker) ++request_.reset_count;
  if (so.request_stop) controller.request_stop(so.stop_reason);
  if (so.clear_controller_fault && controller.clear_fault()) {
    rest_at(controller.stop_setpoint().position - outer_.offset());
  }
  const CatchState s = so.state;
  if (s == CatchState::kEnabling && last_state_ == CatchState::kDisabled) {
    // The brakes held the board where it is: start from there (the set-point plus Δ is where
    // the robot stands, so nothing steps).
    rest_at(rec_.control.pose - outer_.offset());
  }
  last_state_ = s;

  // Motion: while disabled the generator rests at the measured pose (the brakes hold it).
  rec_.time = t;
  rec_.state = s;
  rec_.target = so.target;
  if (s == CatchState::kDisabled) {
    rest_at(rec_.control.pose - outer_.offset());
  } else {
    choose_shaping(s, so, tracking, t);
    freeze_late_corrections(s, so, tracking, t);
    (void)chain_.plan(so.target, s != CatchState::kCatching);
  }
  const MotionStep& ms = chain_.step();
  rec_.otg = ms.otg;
  rec_.otg_status = ms.otg_status;
  rec_.shaped = ms.shaped;
  rec_.setpoint_at_rest = ms.at_rest;
  rec_.unshaped = chain_.shaper_bypassed();
  rec_.corrections_unshaped = chain_.shaped_move_frozen();
  // The outer loop (board_loop.hpp): a new board fit while the controller follows set-points.
  BoardSighting seen;
  const bool new_fit = tracking.board.fits != last_board_fits_;
  last_board_fits_ = tracking.board.fits;
  seen.pose = tracking.board.pose;
  seen.capture_time = 1e-9 * static_cast<double>(tracking.board.capture_ns);
  const bool following =
      so.drives_on && !so.request_stop && controller.mode() == control::ControlMode::kTracking;
  rec_.outer_offset =
      outer_.step(t, ms.shaped.position, so.target, rec_.control.pose, new_fit ? &seen : nullptr,
                  following && s != CatchState::kDisabled);
  const control::ControllerSetpoint setpoint{ms.shaped.position + rec_.outer_offset,
                                             ms.shaped.velocity, ms.shaped.acceleration};
  const control::ControllerMeasurement m{master_.motor_angle(), master_.motor_velocity()};
  rec_.status = chain_.control(setpoint, m, rec_.control);
  master_.command(so.drives_on, rec_.control.torque, rec_.rx);
  request_.board_prior = ms.shaped.position;
  request_.wait_phi = so.wait_phi;
  seen_impact_.on_cycle(s, tracking, rec_.new_tracking);
  return rec_;
}

void ControlStage::apply_tuning(PreparedTuning& tuning) {
  // Both return false only for a changed sample time, which prepare_tuning never makes.
  (void)chain_.generator().stage(tuning.config.motion, tuning.jerk);
  motion_params_ = tuning.config.motion;
  rotation_ = tuning.config.rotation;
  (void)chain_.shaper().stage(tuning.shaper);
  chain_.stage_correction(tuning.correction);
}

SettleDetector::SettleDetector(const CatchParams& params, std::size_t capacity)
    : tolerance_(params.settle_tolerance),
      angle_tolerance_(params.settle_angle_tolerance),
      samples_(std::max<std::size_t>(capacity, 1)) {}

void SettleDetector::add(double t, const Pose& x_d) {
  samples_[head_] = {t, x_d};
  head_ = (head_ + 1) % samples_.size();
  count_ = std::min(count_ + 1, samples_.size());
}

double SettleDetector::settled_time(double until) const {
  const std::size_t n = samples_.size();
  const std::size_t first = (head_ + n - count_) % n;
  std::size_t kept = 0;  // samples before `until`: the oldest `kept` of the ring
  while (kept < count_ && samples_[(first + kept) % n].t < until) ++kept;
  if (kept == 0) return std::numeric_limits<double>::quiet_NaN();
  const Pose& last = samples_[(first + kept - 1) % n].x_d;
  double settled = samples_[first].t;
  for (std::size_t k = 0; k < kept; ++k) {
    const Sample& q = samples_[(first + k) % n];
    if ((q.x_d.head<2>() - last.head<2>()).norm() > tolerance_ ||
        std::abs(q.x_d.z() - last.z()) > angle_tolerance_) {
      settled = q.t;
    }
  }
  return settled;
}

void fill_cycle_sample(const ControlRecord& rec, const DriveMaster& drives, io::CycleSample& c) {
  c.time = rec.time;
  io::copy_to<3>(c.target, rec.target);
  io::copy_to<3>(c.otg_pose, rec.otg.position);
  io::copy_to<3>(c.otg_vel, rec.otg.velocity);
  io::copy_to<3>(c.otg_acc, rec.otg.acceleration);
  io::copy_to<3>(c.shaped_pose, rec.shaped.position);
  io::copy_to<3>(c.shaped_vel, rec.shaped.velocity);
  io::copy_to<3>(c.shaped_acc, rec.shaped.acceleration);
  io::copy_to<3>(c.measured_pose, rec.control.pose);
  io::copy_to<6>(c.force_setpoint, rec.control.cable_force);
  io::copy_to<6>(c.motor_torque, rec.control.torque);
  for (int i = 0; i < cia402::kAxes; ++i) {
    c.statusword[static_cast<std::size_t>(i)] = drives.statusword(i);
  }
  c.control_mode = static_cast<std::uint8_t>(rec.control.mode);
  c.control_status = static_cast<std::uint8_t>(rec.status);
  c.safety_reason = static_cast<std::uint8_t>(rec.control.reason);
  c.otg_status = static_cast<std::uint8_t>(rec.otg_status);
  c.catch_state = static_cast<std::uint8_t>(rec.state);
  c.has_truth = 0;
}

void record_state_events(io::FlightRecorder& recorder, const ControlRecord& rec,
                         const char* fault_reason, CatchState& recorded_state) {
  if (rec.state == recorded_state) return;
  char text[io::kEventTextSize];
  std::snprintf(text, sizeof text, "%s -> %s", to_string(recorded_state), to_string(rec.state));
  (void)recorder.push_event(rec.time, io::EventKind::kStateChange, text);
  if (rec.state == CatchState::kCatching) {
    (void)recorder.push_event(rec.time, io::EventKind::kThrowDetected, "throw detected");
  }
  if (rec.state == CatchState::kFault) {
    (void)recorder.push_event(rec.time, io::EventKind::kFault, fault_reason);
  }
  recorded_state = rec.state;
}

}  // namespace dartcatch::runtime
