#include "runtime/motion_chain.hpp"

#include <stdexcept>

#include "model/forward_kinematics.hpp"

namespace dartcatch::runtime {

CorrectionLimits correction_limits(const motion::MotionParams& motion,
                                   const motion::ShaperDesign& design) {
  CorrectionLimits out;
  out.params = motion;
  // Nothing to bypass without a shaper; no bound for the notch (an IIR, negative response).
  if (design.type == motion::ShaperType::kNone || !design.is_fir() || design.impulses.empty()) {
    return out;
  }
  const double share = design.impulses.front().amplitude;
  motion::MotionLimits& l = out.params.limits;
  l.v_max *= share;
  l.a_max *= share;
  l.omega_max *= share;
  l.omega_dot_max *= share;
  try {
    motion::validate_motion_params(out.params);
    out.jerk = motion::make_jerk_filter_coefficients(out.params);
    out.valid = true;
  } catch (const std::invalid_argument&) {
    out.params = motion;  // a share too small for valid limits: no late corrections
  }
  return out;
}

namespace {

/// p += c: position, velocity and acceleration (x_d = S(r) + c).
void add_to(motion::TrajectoryPoint& p, const motion::TrajectoryPoint& c) {
  p.position += c.position;
  p.velocity += c.velocity;
  p.acceleration += c.acceleration;
}

}  // namespace

MotionChain::MotionChain(const config::Config& c)
    : otg_(c.motion),
      shaper_(c.shaper),
      controller_(c.robot, c.controller, c.force_distribution.exact),
      correction_(c.motion) {
  // The correction's limits go the way of a live tuning's: in force from the first plan().
  stage_correction(correction_limits(c.motion, shaper_.design()));
}

Pose MotionChain::home(const Pose& home, const std::optional<CableVector>& reference,
                       const CableVector& motor_angle) {
  Pose at = home;
  if (reference) {
    controller_.calibrate(home, *reference);
    Pose x = home;
    const CableVector q = controller_.cable_lengths(motor_angle);
    if (model::forward_kinematics(controller_.robot(), q, x).status == model::FkStatus::kConverged)
      at = x;
  }
  // The same offsets as the reference's (x is its pose of these angles); resets the controller
  // to hold there.
  controller_.calibrate(at, motor_angle);
  rest_at(at);
  return at;
}

void MotionChain::rest_at(const Pose& pose) {
  motion::TrajectoryPoint rest;
  rest.position = pose;
  otg_.reset(rest);
  shaper_.reset(rest);
  unshaped_ = false;
  frozen_ = returning_ = false;
  step_.otg = step_.shaped = otg_.output();
  step_.otg_status = motion::OtgStatus::kFinished;
  step_.at_rest = true;
}

void MotionChain::stage_correction(const CorrectionLimits& limits) {
  staged_ = limits;
  staged_pending_ = true;
}

void MotionChain::freeze_shaped_move(const Pose& target) {
  if (frozen_ || unshaped_ || !corrections_valid_ || staged_pending_) return;
  motion::TrajectoryPoint zero;
  correction_.reset(zero);
  // One step at rest on zero puts staged limits in force (a generator takes new parameters
  // only while it rests on its target; the first correction may already have one).
  (void)correction_.step(Pose::Zero(), zero);
  frozen_ = true;
  returning_ = false;
  frozen_target_ = last_target_ = target;
  main_status_ = step_.otg_status;
}

const MotionStep& MotionChain::plan_frozen(const Pose& target, bool may_resume_shaping) {
  if (may_resume_shaping && target != last_target_) returning_ = true;
  last_target_ = target;
  // The correction: the target's change since the freeze once the move has finished (before,
  // both would run at their limits); for a return, back to zero first.
  Pose goal = Pose::Zero();
  if (!returning_ && main_status_ == motion::OtgStatus::kFinished) goal = target - frozen_target_;
  motion::TrajectoryPoint c;
  const motion::OtgStatus cs = correction_.step(goal, c);
  if (returning_ && cs == motion::OtgStatus::kFinished) frozen_target_ = target;
  main_status_ = otg_.step(frozen_target_, step_.otg);
  step_.shaped = shaper_.step(step_.otg);
  add_to(step_.otg, c);
  add_to(step_.shaped, c);
  const bool finished =
      main_status_ == motion::OtgStatus::kFinished && cs == motion::OtgStatus::kFinished;
  step_.otg_status = main_status_ != motion::OtgStatus::kFinished ? main_status_ : cs;
  step_.at_rest = finished && shaper_.at_rest();
  if (step_.at_rest && may_resume_shaping) {
    // Plain again where the set-point rests: generator and shaper there, no step.
    otg_.reset(step_.otg);
    shaper_.reset(step_.otg);
    frozen_ = returning_ = false;
  }
  return step_;
}

const MotionStep& MotionChain::plan(const Pose& target, bool may_resume_shaping) {
  if (frozen_) return plan_frozen(target, may_resume_shaping);
  if (staged_pending_ && !shaper_.has_pending_params() && !otg_.has_pending_params()) {
    // The shaper and the generator took their new parameters: the correction limits follow.
    corrections_valid_ = staged_.valid && correction_.stage(staged_.params, staged_.jerk);
    staged_pending_ = false;
  }
  const motion::OtgStatus os = otg_.step(target, step_.otg);
  step_.otg_status = os;
  if (unshaped_ && may_resume_shaping && os == motion::OtgStatus::kFinished) {
    shaper_.reset(step_.otg);
    unshaped_ = false;
  }
  if (unshaped_) {
    step_.shaped = step_.otg;
    step_.at_rest = os == motion::OtgStatus::kFinished;
  } else {
    step_.shaped = shaper_.step(step_.otg);
    step_.at_rest = os == motion::OtgStatus::kFinished && shaper_.at_rest();
  }
  return step_;
}

control::ControlStatus MotionChain::control(const control::ControllerMeasurement& m,
                                            control::ControllerOutput& out) {
  return control({step_.shaped.position, step_.shaped.velocity, step_.shaped.acceleration}, m, out);
}

control::ControlStatus MotionChain::control(const control::ControllerSetpoint& setpoint,
                                            const control::ControllerMeasurement& m,
                                            control::ControllerOutput& out) {
  return controller_.step(setpoint, m, out);
}

}  // namespace dartcatch::runtime
