#pragma once
// The robot as the thesis models it (Eq. 2.17): rigid cables, ideal torque, no friction, no frame
// motion. A reference plant for controller tests and the first headless demo; the
// full-fidelity plant (elastic cables, friction, frame mode, drives) builds on the same model.
//
// State: pose x and velocity ẋ. Inputs: motor torques T, held constant over a step.
// Integration: classical Runge–Kutta 4 at the plant rate (32 kHz by default).
// Real-time safe (no allocation).

#include "common/types.hpp"
#include "model/cable_robot.hpp"

namespace dartcatch::sim {

class RigidPlant {
 public:
  explicit RigidPlant(const model::RobotParams& params);

  /// Puts the EE at rest at `pose`; motor angles are zero there (the homing reference).
  void reset(const Pose& pose, const Pose& velocity = Pose::Zero());

  /// Advances by dt [s] with torques T [N·m]. Returns the model's status; on failure (pose left
  /// the realisable set) the state is unchanged.
  [[nodiscard]] model::PoseStatus step(const CableVector& T, double dt);

  [[nodiscard]] const Pose& pose() const { return x_; }
  [[nodiscard]] const Pose& velocity() const { return xd_; }
  /// Encoder view: motor angles ξ [rad] and velocities ξ̇ [rad/s] (Eq. 2.12).
  [[nodiscard]] CableVector motor_angle() const;
  [[nodiscard]] CableVector motor_velocity() const;
  /// Cable forces τ [N] during the last step (Eq. 2.13; negative = the cable would go slack).
  [[nodiscard]] const CableVector& cable_force() const { return tau_; }
  [[nodiscard]] const model::CableRobot& robot() const { return robot_; }

 private:
  model::CableRobot robot_;
  Pose x_ = Pose::Zero(), xd_ = Pose::Zero();
  CableVector q_home_ = CableVector::Zero();
  CableVector tau_ = CableVector::Zero();
};

}  // namespace dartcatch::sim
