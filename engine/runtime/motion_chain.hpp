#pragma once
// The motion and control chain of one control cycle — the one place where the three are wired:
//
//   target ──► OTG (+ jerk filter, Sect. 4.3) ──► input shaper (Sect. 5.3) ──► PD+ (Eq. 3.12)
//                                                                                  │ torques
//   motor angles ξ, ξ̇ (the drives' encoders, or a simulated plant's) ─────────────┘
//
// ControlStage (the catch core: state machine + this chain + CiA 402 master) and LockstepLoop
// (positioning tasks and closed-loop tests on a plant, no drives) both run it, so that a move
// of `dartcatch-cli move` and the move of a catch are the same computation. A catch whose
// shaped move cannot end before its deadline bypasses the shaper for that move
// (bypass_shaper(); ControlStage decides). Real-time safe after construction.

#include <optional>

#include "config/config.hpp"
#include "control/controller.hpp"
#include "motion/input_shaper.hpp"
#include "motion/trajectory_generator.hpp"

namespace dartcatch::runtime {

/// The set-points of one cycle.
struct MotionStep {
  motion::TrajectoryPoint otg;  ///< the generator's output, before shaping
  motion::OtgStatus otg_status = motion::OtgStatus::kFinished;
  motion::TrajectoryPoint shaped;  ///< after shaping (x_d): the controller's set-point
  /// The generator finished and the shaper (if it runs) is at rest: the set-point is still.
  bool at_rest = true;
};

class MotionChain {
 public:
  /// Throws std::invalid_argument on inconsistent parameters (see the components).
  explicit MotionChain(const config::Config& config);

  /// Generator and shaper at rest at `pose`, shaping on.
  void rest_at(const Pose& pose);

  /// Homing (runtime.yaml home, homing): relates the motors' angles `motor_angle` to the cable
  /// lengths and rests where the board stands, which it returns — `home` itself without a
  /// `reference`; with the encoders' reading at home (`reference`), the forward kinematics of
  /// `motor_angle` (home if it does not converge). Real-time safe (fixed sizes, bounded FK).
  Pose home(const Pose& home, const std::optional<CableVector>& reference,
            const CableVector& motor_angle);

  /// The set-point of this cycle towards `target`. While the shaper is bypassed and
  /// `may_resume_shaping`, shaping resumes once the generator is at rest (the shaper restarts at
  /// rest there, so its output continues without a step).
  const MotionStep& plan(const Pose& target, bool may_resume_shaping = true);

  /// The PD+ controller on the set-point of the last plan() (or `setpoint`) and the motors'
  /// feedback.
  control::ControlStatus control(const control::ControllerMeasurement& m,
                                 control::ControllerOutput& out);
  control::ControlStatus control(const control::ControllerSetpoint& setpoint,
                                 const control::ControllerMeasurement& m,
                                 control::ControllerOutput& out);

  /// The current move runs without the input shaper (from the next plan() on).
  void bypass_shaper() { unshaped_ = true; }
  [[nodiscard]] bool shaper_bypassed() const { return unshaped_; }

  [[nodiscard]] const MotionStep& step() const { return step_; }
  [[nodiscard]] motion::TrajectoryGenerator& generator() { return otg_; }
  [[nodiscard]] const motion::TrajectoryGenerator& generator() const { return otg_; }
  [[nodiscard]] motion::InputShaper& shaper() { return shaper_; }
  [[nodiscard]] const motion::InputShaper& shaper() const { return shaper_; }
  [[nodiscard]] control::Controller& controller() { return controller_; }
  [[nodiscard]] const control::Controller& controller() const { return controller_; }

 private:
  motion::TrajectoryGenerator otg_;
  motion::InputShaper shaper_;
  control::Controller controller_;
  MotionStep step_;
  bool unshaped_ = false;
};

}  // namespace dartcatch::runtime
