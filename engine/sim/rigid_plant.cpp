#include "sim/rigid_plant.hpp"

namespace dartcatch::sim {

RigidPlant::RigidPlant(const model::RobotParams& robot, const SimParams& params)
    : robot_(robot), dt_(1.0 / params.plant_rate) {
  reset(Pose::Zero());
}

void RigidPlant::reset(const Pose& pose) {
  x_ = pose;
  xd_.setZero();
  (void)robot_.inverse_kinematics(pose, q_home_);
  tau_.setZero();
}

model::PoseStatus RigidPlant::step(const CableVector& T, double dt) {
  using model::PoseStatus;
  Pose a1, a2, a3, a4;
  CableVector tau;
  PoseStatus s = robot_.forward_dynamics(x_, xd_, T, a1, &tau);
  if (s != PoseStatus::kOk) return s;
  const Pose x2 = x_ + 0.5 * dt * xd_, v2 = xd_ + 0.5 * dt * a1;
  if ((s = robot_.forward_dynamics(x2, v2, T, a2)) != PoseStatus::kOk) return s;
  const Pose x3 = x_ + 0.5 * dt * v2, v3 = xd_ + 0.5 * dt * a2;
  if ((s = robot_.forward_dynamics(x3, v3, T, a3)) != PoseStatus::kOk) return s;
  const Pose x4 = x_ + dt * v3, v4 = xd_ + dt * a3;
  if ((s = robot_.forward_dynamics(x4, v4, T, a4)) != PoseStatus::kOk) return s;
  x_ += dt / 6.0 * (xd_ + 2.0 * v2 + 2.0 * v3 + v4);
  xd_ += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  tau_ = tau;
  return PoseStatus::kOk;
}

void RigidPlant::advance(const CableVector& T, int steps) {
  if (brakes_ != 0) {  // rigid cables: a held winch fixes its cable length; see set_brakes()
    xd_.setZero();
    return;
  }
  for (int i = 0; i < steps; ++i) {
    if (step(T, dt_) != model::PoseStatus::kOk) return;  // stuck at the realisable boundary
  }
}

CableVector RigidPlant::motor_angle() const {
  CableVector q;
  (void)robot_.inverse_kinematics(x_, q);
  return (q - q_home_) / robot_.params().winch_ratio;
}

CableVector RigidPlant::motor_velocity() const {
  CableVector q;
  Jacobian J;
  (void)robot_.inverse_kinematics(x_, q, &J);
  return J * xd_ / robot_.params().winch_ratio;
}

}  // namespace dartcatch::sim
