#pragma once
// The robot as the thesis models it (Eq. 2.17): rigid cables, ideal torque, no friction, no frame
// motion. The reference plant for controller tests; sim::ElasticPlant is the full-fidelity one.
//
// State: pose x and velocity ẋ. Inputs: motor torques T, held constant over a step.
// Integration: classical Runge–Kutta 4 at the plant rate (simulator.yaml: plant_rate).
// Real-time safe (no allocation).

#include "model/cable_robot.hpp"
#include "sim/robot_plant.hpp"

namespace dartcatch::sim {

class RigidPlant final : public RobotPlant {
 public:
  RigidPlant(const model::RobotParams& robot, const SimParams& params);

  void reset(const Pose& pose) override;
  void advance(const CableVector& T, int steps) override;
  /// With rigid cables, one held winch already pins the EE to a 2-D set and three pin it
  /// completely; this model simplifies to "any brake holds the EE at rest" (the elastic plant
  /// holds each winch on its own).
  void set_brakes(std::uint8_t mask) override { brakes_ = mask; }
  [[nodiscard]] std::uint8_t brakes() const override { return brakes_; }

  /// One RK4 step of dt [s]. On failure (the pose left the realisable set) the state is
  /// unchanged and the status says why.
  [[nodiscard]] model::PoseStatus step(const CableVector& T, double dt);

  [[nodiscard]] CableVector motor_angle() const override;
  [[nodiscard]] CableVector motor_velocity() const override;
  [[nodiscard]] Pose pose() const override { return x_; }
  [[nodiscard]] Pose velocity() const override { return xd_; }
  /// Cable forces τ [N] during the last step (Eq. 2.13; negative = the cable would go slack).
  [[nodiscard]] CableVector cable_force() const override { return tau_; }
  [[nodiscard]] double frame_displacement() const override { return 0.0; }
  [[nodiscard]] const model::CableRobot& robot() const { return robot_; }
  void set_payload(double mass) override { robot_.set_payload(mass); }

 private:
  model::CableRobot robot_;
  double dt_;
  std::uint8_t brakes_ = 0;
  Pose x_ = Pose::Zero(), xd_ = Pose::Zero();
  CableVector q_home_ = CableVector::Zero();
  CableVector tau_ = CableVector::Zero();
};

}  // namespace dartcatch::sim
