#include "runtime/motion_chain.hpp"

#include "model/forward_kinematics.hpp"

namespace dartcatch::runtime {

MotionChain::MotionChain(const config::Config& c)
    : otg_(c.motion),
      shaper_(c.shaper),
      controller_(c.robot, c.controller, c.force_distribution.exact) {}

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
  step_.otg = step_.shaped = otg_.output();
  step_.otg_status = motion::OtgStatus::kFinished;
  step_.at_rest = true;
}

const MotionStep& MotionChain::plan(const Pose& target, bool may_resume_shaping) {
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
