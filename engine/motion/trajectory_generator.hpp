#pragma once
// Online trajectory generator (OTG) of thesis Sect. 4.3, Algorithm 4.1 (with ERRATA.md):
// a time-optimal-for-straight-motions, acceleration-limited trajectory (r̂, v̂, â) towards a
// set-point that may change at every cycle, followed by a linear jerk filter (Sect. 4.3.3).
//
//   set-point x_set[k] ──► Alg. 4.1 translation (2D, 2-norm limits) ─┐  (r̂, v̂, â)[k]   (r, v, a)[k]
//                     └──► Alg. 4.1 rotation (1D special case)     ──┴─► jerk filter G ──► out
//
// The generator feeds back only its own state (never measurements). The jerk filter is one LTI
// filter applied to all three unfiltered signals r̂, v̂, â (see jerk_filter.hpp for why).
// Usage (one instance per control loop, Ruckig style):
//   TrajectoryGenerator otg(params);            // allocates here, never in step()
//   otg.reset(current_state);
//   every T_s: status = otg.step(target, out);

#include <cstdint>
#include <string>

#include "motion/jerk_filter.hpp"
#include "motion/trajectory.hpp"

namespace dartcatch::motion {

enum class OtgStatus : std::uint8_t {
  kWorking,        ///< moving (or the filter still settling) towards the set-point
  kFinished,       ///< the output equals (x_set, 0, 0) exactly
  kInvalidTarget,  ///< the target holds a non-finite value; it was ignored, the motion continues
                   ///< towards the last valid set-point
};

/// State of one Algorithm 4.1 instance: the unfiltered trajectory (r̂, v̂, â) in a plane.
/// The rotation uses the same algorithm embedded in the plane as (φ, 0): v̂_⊥ ≡ 0 then
/// (Sect. 4.3.2), so it is exactly the 1D special case.
struct PlanarState {
  Vec2 r = Vec2::Zero();  ///< r̂ [m] or [rad]
  Vec2 v = Vec2::Zero();  ///< v̂ [m/s] or [rad/s]
  Vec2 a = Vec2::Zero();  ///< â [m/s²] or [rad/s²], held constant over the next T_s (ZOH)
};

/// Which branch of Algorithm 4.1 chose the last â (for tests and telemetry).
enum class OtgCase : std::uint8_t {
  kAtRest,        ///< at the set-point, â = 0
  kAcceleration,  ///< case (I), Eq. 4.22/4.23, possibly velocity-limited by Eq. 4.29
  kBraking,       ///< case (II), Eq. 4.17 (ERRATA sign)/4.25, limited by Eq. 4.26
  kTermination,   ///< Step VI: reach the set-point at rest within two samples (Eq. 4.35)
};

/// One step of Algorithm 4.1 (Step 1 integration is done by the caller): given the unfiltered
/// state at time k (already integrated), choose â[k] towards `target` under `v_max`, `a_max`.
/// Writes state.a (and snaps state.r/state.v when the set-point is reached). Real-time safe.
OtgCase plan_acceleration(PlanarState& state, const Vec2& target, double v_max, double a_max,
                          double sample_time);

class TrajectoryGenerator {
 public:
  /// Validates `params` (throws std::invalid_argument naming the field and range) and
  /// pre-allocates the jerk filter for the largest supported length. Not real-time safe.
  explicit TrajectoryGenerator(const MotionParams& params);

  /// Restarts from `state` (at rest or moving): the unfiltered trajectory and the filter
  /// memory are set so that the output continues `state` consistently (the filter history is
  /// that of a constant-acceleration past). Real-time safe (bounded O(N_FIR) loop).
  void reset(const TrajectoryPoint& state);

  /// One cycle T_s towards `target` = [x_set [m], y_set [m], φ_set [rad]] (may change at any
  /// cycle). Fills `out` with the filtered, jerk-limited sample (r, v, a)[k]. Real-time safe:
  /// no allocation, no exceptions, bounded time. Applies pending parameters when at rest.
  [[nodiscard]] OtgStatus step(const Pose& target, TrajectoryPoint& out);

  /// Live tuning: validates `params`; on success stores them to be applied at the next step()
  /// that finds the trajectory finished (output at rest at the set-point), so that no output
  /// jumps. Returns false and, if `error` is given, a message naming the field and its range;
  /// nothing is applied then. The sample time must not change. Not real-time safe (builds
  /// filter coefficients and strings); call from the same thread as step() or synchronise.
  [[nodiscard]] bool request_params(const MotionParams& params, std::string* error = nullptr);
  /// True while a requested parameter set waits for the trajectory to come to rest.
  [[nodiscard]] bool has_pending_params() const { return pending_valid_; }
  /// Live tuning for a real-time thread: stages `params` with their `coefficients`, both made
  /// and validated off that thread (validate_motion_params, make_jerk_filter_coefficients), as
  /// request_params() does. False (nothing staged) if the sample time differs. Real-time safe.
  [[nodiscard]] bool stage(const MotionParams& params, const JerkFilterCoefficients& coefficients);

  [[nodiscard]] const MotionParams& params() const { return params_; }
  /// The unfiltered (acceleration-limited, unbounded jerk) trajectory of the last step.
  [[nodiscard]] TrajectoryPoint unfiltered() const;
  /// Branch of Algorithm 4.1 used for the translation / rotation in the last step.
  [[nodiscard]] OtgCase translation_case() const { return translation_case_; }
  [[nodiscard]] OtgCase rotation_case() const { return rotation_case_; }
  /// The last output sample.
  [[nodiscard]] const TrajectoryPoint& output() const { return out_; }

 private:
  void apply_params(const MotionParams& params, const JerkFilterCoefficients& coefficients);

  MotionParams params_;
  JerkFilter filter_;
  PlanarState translation_;
  PlanarState rotation_;  ///< (φ̂, 0) and derivatives
  Pose last_target_ = Pose::Zero();
  TrajectoryPoint out_;
  OtgCase translation_case_ = OtgCase::kAtRest;
  OtgCase rotation_case_ = OtgCase::kAtRest;

  MotionParams pending_{};
  JerkFilterCoefficients pending_coefficients_{};
  bool pending_valid_ = false;
};

}  // namespace dartcatch::motion
