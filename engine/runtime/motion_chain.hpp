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
// (bypass_shaper(); ControlStage decides), and a catch's last corrections bypass it
// (freeze_shaped_move(), below). Real-time safe after construction.
//
// Late corrections unshaped. A change of the target reaches the shaper's output a shaper's
// duration late (the ZV's second impulse, 83 ms), so the corrections that a catch's last
// predictions make arrive after the impact. Once frozen, the generator r goes on to the target
// it had (the move begun, shaped as before, S(r)), and a second generator c — the correction —
// plans the target's later changes from zero, unshaped:
//
//   x_d = S(r) + c,   c → target − frozen target          (position, velocity, acceleration)
//
// x_d keeps the generator's limits (motion.yaml), which the controller's cable forces are made
// for (an unshaped catch runs at them): c starts only once r has finished, when the shaper's
// output is the tail of its later impulses, within (1 − A₁) of each limit (A₁ the first
// impulse's share, Σ A_i = 1, A_i > 0), and c runs within A₁ of each limit (ZV: A₁ ≈ 0.52).
// A return (a new target while shaping may resume) first takes c back to zero, then r goes there,
// shaped. Once r, c and the shaper rest and shaping may resume, the chain is plain again
// without a step. Without a later change c stays 0 and x_d is S(r) to the bit.

#include <optional>

#include "config/config.hpp"
#include "control/controller.hpp"
#include "motion/input_shaper.hpp"
#include "motion/trajectory_generator.hpp"

namespace dartcatch::runtime {

/// The correction generator's limits for a shaper design (MotionChain::freeze_shaped_move): the
/// generator's limits times the share A₁ of the design's first impulse. `valid` is false without
/// a shaper (nothing to bypass), where the bound does not hold (the notch, an IIR) or where A₁ is
/// too small for valid limits. Not
/// real-time safe (builds the jerk filter's coefficients).
struct CorrectionLimits {
  bool valid = false;
  motion::MotionParams params;
  motion::JerkFilterCoefficients jerk;
};
[[nodiscard]] CorrectionLimits correction_limits(const motion::MotionParams& motion,
                                                 const motion::ShaperDesign& design);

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
  /// From the next plan() on, the shaper keeps the move towards `target` and the target's later
  /// changes reach the set-point unshaped (header comment). Nothing if the shaper is bypassed,
  /// the move already frozen, or the shaper's design has no valid correction limits (or new
  /// ones wait for the shaper to rest). Real-time safe.
  void freeze_shaped_move(const Pose& target);
  /// The shaped move is frozen: changes of the target go unshaped.
  [[nodiscard]] bool shaped_move_frozen() const { return frozen_; }
  /// The correction generator c (its output is the unshaped part of the set-point while frozen).
  [[nodiscard]] const motion::TrajectoryGenerator& correction() const { return correction_; }
  /// Live tuning: the correction limits of the shaper and generator parameters just staged
  /// (made off the real-time thread with correction_limits); they take effect once both are in
  /// force. Real-time safe (fixed sizes).
  void stage_correction(const CorrectionLimits& limits);

  [[nodiscard]] const MotionStep& step() const { return step_; }
  [[nodiscard]] motion::TrajectoryGenerator& generator() { return otg_; }
  [[nodiscard]] const motion::TrajectoryGenerator& generator() const { return otg_; }
  [[nodiscard]] motion::InputShaper& shaper() { return shaper_; }
  [[nodiscard]] const motion::InputShaper& shaper() const { return shaper_; }
  [[nodiscard]] control::Controller& controller() { return controller_; }
  [[nodiscard]] const control::Controller& controller() const { return controller_; }

 private:
  const MotionStep& plan_frozen(const Pose& target, bool may_resume_shaping);

  motion::TrajectoryGenerator otg_;
  motion::InputShaper shaper_;
  control::Controller controller_;
  MotionStep step_;
  bool unshaped_ = false;
  // Late corrections (header comment).
  motion::TrajectoryGenerator correction_;
  bool corrections_valid_ = false;  ///< the correction limits in force fit the shaper in force
  CorrectionLimits staged_;
  bool staged_pending_ = false;
  bool frozen_ = false;
  bool returning_ = false;  ///< frozen, and a new target came while shaping may resume
  Pose frozen_target_ = Pose::Zero();
  Pose last_target_ = Pose::Zero();
  motion::OtgStatus main_status_ = motion::OtgStatus::kFinished;
};

}  // namespace dartcatch::runtime
