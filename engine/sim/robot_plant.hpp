#pragma once
// What a closed loop needs from a simulated robot: torques in, encoder readings out, plus the
// ground truth for tests and reports. Implemented by RigidPlant (the model of Eq. 2.17) and
// ElasticPlant (elastic cables, friction, frame mode). Real-time safe calls (no allocation).

#include <memory>

#include "common/types.hpp"
#include "model/robot_params.hpp"
#include "sim/sim_params.hpp"

namespace dartcatch::sim {

enum class PlantKind : std::uint8_t {
  kRigid,    ///< thesis Eq. 2.17: rigid cables, no friction, no frame motion
  kElastic,  ///< the full-fidelity plant of issue 5
};

class RobotPlant {
 public:
  virtual ~RobotPlant() = default;

  /// At rest at `pose` (inertial frame = robot frame at rest); motor angles read 0 there.
  virtual void reset(const Pose& pose) = 0;
  /// Advances `steps` plant steps of 1/plant_rate with the torques T [N·m] held.
  virtual void advance(const CableVector& T, int steps) = 0;
  /// Holding brakes of the winches (bit i: winch i held at its angle, its motor torque has no
  /// effect). A CiA 402 drive engages its brake whenever it is not in "operation enabled", so a
  /// disabled or faulted axis keeps its cable length instead of letting the cable run slack.
  /// Mass carried on the board besides the end effector's, e.g. darts stuck in it [kg]
  /// (model::CableRobot::set_payload). A plant without one ignores it.
  virtual void set_payload(double /*mass*/) {}
  virtual void set_brakes(std::uint8_t mask) = 0;
  [[nodiscard]] virtual std::uint8_t brakes() const = 0;

  /// Encoders: motor angles ξ [rad] and velocities ξ̇ [rad/s].
  [[nodiscard]] virtual CableVector motor_angle() const = 0;
  [[nodiscard]] virtual CableVector motor_velocity() const = 0;
  /// Ground truth: the EE pose and velocity in the inertial (camera) frame.
  [[nodiscard]] virtual Pose pose() const = 0;
  [[nodiscard]] virtual Pose velocity() const = 0;
  /// Tension in each cable [N] (≤ 0 would mean slack for the rigid model).
  [[nodiscard]] virtual CableVector cable_force() const = 0;
  /// Sideways displacement of the frame [m] (0 for the rigid model).
  [[nodiscard]] virtual double frame_displacement() const = 0;
};

/// Builds the plant of the given kind.
[[nodiscard]] std::unique_ptr<RobotPlant> make_plant(PlantKind kind,
                                                     const model::RobotParams& robot,
                                                     const SimParams& params);

}  // namespace dartcatch::sim
