#pragma once
// Deterministic lockstep run of the motion and control chain (motion_chain.hpp, the one the
// catch core runs) against a simulated plant:
//
//   target ──► MotionChain: OTG (+ jerk filter) → input shaper → PD+ controller ──► plant
//                                                             ▲  motor angles ξ, ξ̇  │
//                                                             └────────────────────┘
//
// The plant is the rigid model of Eq. 2.17 or the full-fidelity elastic plant (sim::PlantKind).
// One `step()` is one control cycle T_s; the plant advances plant_rate/control_rate substeps
// with the torques held. As fast as the CPU allows; the same for a given configuration every
// time. Used by closed-loop tests and by `dartcatch-cli move`: the motion and control chain without
// drives, state machine or tracking — a catch runs the same chain inside the catch core
// (catch_stages.hpp ControlStage: CatchLoop in lockstep, PacedEngine in real time).
// Real-time safe after construction (no allocation in step).

#include "config/config.hpp"
#include "runtime/motion_chain.hpp"
#include "sim/robot_plant.hpp"

namespace dartcatch::runtime {

/// Everything one cycle produced, for telemetry, traces and tests.
struct CycleRecord {
  double time = 0.0;                  ///< k·T_s [s]
  control::ControllerOutput control;  ///< torques, forces, x̂, errors, mode, reason
  control::ControlStatus status = control::ControlStatus::kOk;
  motion::OtgStatus otg = motion::OtgStatus::kFinished;
  /// The generator finished and the shaper is at rest: the set-point no longer moves.
  bool setpoint_at_rest = true;
  Pose true_pose = Pose::Zero();                  ///< the plant's pose (ground truth) [m, m, rad]
  CableVector plant_force = CableVector::Zero();  ///< τ carried by the plant's cables [N]
  double frame_displacement = 0.0;                ///< the frame's sideways displacement [m]
};

class LockstepLoop {
 public:
  /// Throws std::invalid_argument on inconsistent parameters (see the components).
  explicit LockstepLoop(const config::Config& config,
                        sim::PlantKind plant = sim::PlantKind::kRigid);

  /// Everything at rest at `pose`: plant, generator, controller (homing at that pose).
  void reset(const Pose& pose = Pose::Zero());

  /// One cycle towards `target` through the trajectory generator and the input shaper.
  [[nodiscard]] const CycleRecord& step(const Pose& target);
  /// One cycle with an explicit set-point (bypasses the generator; tests, replays).
  [[nodiscard]] const CycleRecord& step_setpoint(const control::ControllerSetpoint& setpoint);

  [[nodiscard]] motion::TrajectoryGenerator& generator() { return chain_.generator(); }
  [[nodiscard]] motion::InputShaper& shaper() { return chain_.shaper(); }
  [[nodiscard]] control::Controller& controller() { return chain_.controller(); }
  [[nodiscard]] sim::RobotPlant& plant() { return *plant_; }
  [[nodiscard]] double sample_time() const { return dt_; }

 private:
  MotionChain chain_;
  std::unique_ptr<sim::RobotPlant> plant_;
  double dt_;
  int substeps_;
  long cycle_ = 0;
  CycleRecord record_;
};

}  // namespace dartcatch::runtime
