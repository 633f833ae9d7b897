#pragma once
// Rotation planning (thesis Sect. 6.6, Eq. 6.49–6.50): the board set-point pose x_set = [x, y, φ]
// that puts the chosen target area's target point (r_t, φ_t) onto the predicted impact point.
//
//   φ_p     = atan2(−x̂_p, ŷ_p) if x̂_p² + ŷ_p² > r_min², else the last accepted φ_p (φ_p[0] = 0)
//   φ_set   = K_φ · wrap(φ_p − φ_t)                                           (Eq. 6.49a)
//   r_set   = r̂_p − r_t [−sin(φ_set + φ_t), cos(φ_set + φ_t)]ᵀ                 (Eq. 6.50)
//
// φ is counter-clockwise from 12 o'clock (ERRATA Eq. 6.49), the EE angle φ counter-clockwise about
// +z (towards the thrower), so a board point b lands at r_set + R(φ_set) b. K_φ = 0: pure
// translation; K_φ = 1: the target is turned to the polar angle of the impact and the remaining
// translation is radial. Bull and outer bull: φ_set = 0, pure translation (thesis: φ_t undefined).
//
// Deviation from the printed Eq. 6.49a: φ_p − φ_t is wrapped to (−π, π], so the board never turns
// the long way round (e.g. φ_p = 170°, φ_t = −170° asks for 20°, not 340°).
//
// Aim offset (rotation.aim_offset, board coordinates): the board point b put onto the impact
// is the target point plus the offset, (r_t, φ_t) its polar form; zero leaves the target point.
//
// Workspace: x_set is never sent out of range. If |φ_set| > phi_max (rotation.phi_max, at most
// robot.yaml's workspace.phi_max) it is clipped and r_set is
// recomputed with the clipped angle (Eq. 6.50), so the target still lands on the impact point if
// that translation is reachable (status kRotationClipped). If ‖r_set‖ > radius, r_set is scaled
// back onto the workspace circle and the target will miss (status kTranslationClipped).
//
// plan() is real-time safe (no allocation, no exceptions). The planner keeps one value of state,
// the last accepted φ_p; reset() restores φ_p[0] = 0 for the next throw.

#include <cstdint>

#include "common/config_node.hpp"
#include "common/types.hpp"
#include "model/dartboard.hpp"
#include "model/robot_params.hpp"

namespace dartcatch::tracking {

struct RotationPlannerParams {
  double k_phi;  ///< K_φ ∈ [0, 1] (Eq. 6.49a): 0.5
  double r_min;  ///< [m] below this impact radius φ_p is held (Eq. 6.49b)
  /// [rad] largest |φ_set| planned for a catch (the smaller of this and robot.yaml's
  /// workspace.phi_max): the wrench-feasible workspace was verified for |φ| ≤ 30°, and beyond
  /// that the elastic cables go slack at the accelerations of a catch.
  double phi_max;
  /// [m] set-points stay this far inside robot.yaml's workspace radius, so that the trajectory
  /// generator's overshoot after a large jump (≤ 2.4 mm, docs/trajectory-generator.md) never
  /// carries the set-point out of the workspace (the controller would stop the robot).
  double radius_margin;
  /// [m] board coordinates (x right, y up from the bull): the point aimed at is the target
  /// point plus this — the operator's correction of a systematic offset between the predicted
  /// and the seen impact (runtime/seen_impact.hpp). Optional in the file, default [0, 0].
  Vec2 aim_offset = Vec2::Zero();
};

/// Reads the `rotation` section of resources/config/prediction.yaml.
RotationPlannerParams parse_rotation_planner_params(const ConfigNode& node);

enum class PlanStatus : std::uint8_t {
  kOk = 0,              ///< exact: the target point lands on the impact point
  kRotationClipped,     ///< |φ_set| clipped to phi_max, translation adapted: still exact
  kTranslationClipped,  ///< ‖r_set‖ clipped to the workspace radius: the target will be missed
  kInvalidInput,        ///< non-finite impact or not one of the 82 target areas: x_set unchanged
};

[[nodiscard]] const char* to_string(PlanStatus s);

struct PlanInput {
  Vec2 predicted_impact = Vec2::Zero();  ///< r̂_p = (x̂_p, ŷ_p) [m], robot frame
  model::TargetArea target{model::Ring::kBull, 0};
};

struct PlanOutput {
  Pose new_set_point = Pose::Zero();  ///< x_set = [x [m], y [m], φ [rad]]
  double phi_p = 0.0;                 ///< accepted polar angle of the impact [rad]
  bool clipped = false;               ///< any clipping (status ≠ kOk)
};

class RotationPlanner {
 public:
  /// Copies the board geometry (target points) and the robot's workspace limits.
  RotationPlanner(const RotationPlannerParams& params, const model::BoardParams& board,
                  const model::RobotParams& robot);

  /// Eq. 6.49–6.50 with workspace clipping. Real-time safe.
  [[nodiscard]] PlanStatus plan(const PlanInput& in, PlanOutput& out);
  /// φ_p[0] = 0 (Eq. 6.49b) for a new throw.
  void reset() { phi_p_ = 0.0; }

  [[nodiscard]] const RotationPlannerParams& params() const { return params_; }
  [[nodiscard]] const model::Dartboard& board() const { return board_; }

 private:
  RotationPlannerParams params_;
  model::Dartboard board_;
  double workspace_radius_;
  double workspace_phi_;
  double phi_p_ = 0.0;
};

}  // namespace dartcatch::tracking
