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
// that translation is reachable (status kRotationClipped). If ‖r_set‖ is then beyond the radius,
// the board turns further, up to phi_reach, by as little as brings r_set inside (Eq. 6.50: turning
// the target point towards the impact's polar angle shortens r_set; status kRotationExtended:
// still exact) — the target point of a double swung towards a far impact instead of a certain
// miss. If no rotation up to phi_reach reaches, r_set is scaled back onto the workspace circle
// at the rotation that comes nearest and the target will miss (status kTranslationClipped).
//
// Darts in the board (issue 19): with stuck darts given (PlanInput::stuck, board coordinates,
// stuck_darts.hpp) the target point is no longer the area's centroid. The planner searches a grid
// of points inside the area (`clearance.edge_margin` inside its edges) and a set of board
// rotations in [−phi_max, phi_max] (Eq. 6.49a's φ_set among them) for the pair whose incoming
// dart — its tip on the point, its axis the predicted one turned into the board's coordinates,
// its body (dart_body.hpp) swept back against its predicted velocity by its own length — keeps
// `clearance.margin` from every stuck dart's body, and takes the nearest to Eq. 6.49–6.50's plan
// (cost |b − b_t| + rotation_cost·|φ − φ_set|; the last choice is kept while it stays free, so
// that the catch's move is not sent elsewhere by small changes of the prediction). When no point of
// the area is free (`blocked`), it takes the free point around the area nearest to its target point
// (up to 40 mm away), or, if none is free either, the area's point with the largest gap. Without
// stuck darts: Eq. 6.49–6.50 exactly as above.
//
// plan() is real-time safe (no allocation, no exceptions). The planner keeps the last accepted
// φ_p and its last choice around stuck darts; reset() restores φ_p[0] = 0 for the next throw.

#include <array>
#include <cstdint>

#include "common/config_node.hpp"
#include "common/types.hpp"
#include "model/dart_body.hpp"
#include "model/dartboard.hpp"
#include "model/robot_params.hpp"

namespace dartcatch::tracking {

/// prediction.yaml `rotation.clearance`: the target point around darts in the board.
struct ClearanceParams {
  double margin = 0.004;       ///< the incoming dart's path keeps this gap from stuck darts [m]
  double edge_margin = 0.002;  ///< candidate points stay this far inside the area's edges [m]
  double arrival_pitch =
      0.35;  ///< before the throw: the dart is taken to arrive this far nose-down [rad]
  double rotation_cost =
      0.1;  ///< a rotation away from Eq. 6.49a's counts like this distance [m/rad]
};

struct RotationPlannerParams {
  double k_phi;  ///< K_φ ∈ [0, 1] (Eq. 6.49a): 0.5
  double r_min;  ///< [m] below this impact radius φ_p is held (Eq. 6.49b)
  /// [rad] largest |φ_set| planned for a catch (the smaller of this and robot.yaml's
  /// workspace.phi_max): 30°, the rotations every catch was measured with.
  double phi_max;
  /// [rad] … and for a catch whose translation would leave the workspace at phi_max: the board
  /// turns up to this far (≥ phi_max; robot.yaml's workspace.phi_max at most) to reach it.
  /// Optional in the file, default phi_max (configurations and logs from before it: no reach).
  double phi_reach = 0.0;
  /// [m] set-points stay this far inside robot.yaml's workspace radius, so that the trajectory
  /// generator's overshoot after a large jump (≤ 2.4 mm, docs/trajectory-generator.md) never
  /// carries the set-point out of the workspace (the controller would stop the robot).
  double radius_margin;
  /// [m] board coordinates (x right, y up from the bull): the point aimed at is the target
  /// point plus this — the operator's correction of the session's landing offset
  /// (runtime/seen_impact.hpp). Optional in the file, default [0, 0].
  Vec2 aim_offset = Vec2::Zero();
  ClearanceParams clearance{};  ///< around darts in the board
};

/// Reads the `rotation` section of resources/config/prediction.yaml.
RotationPlannerParams parse_rotation_planner_params(const ConfigNode& node);

enum class PlanStatus : std::uint8_t {
  kOk = 0,              ///< exact: the target point lands on the impact point
  kRotationClipped,     ///< |φ_set| clipped to phi_max, translation adapted: still exact
  kTranslationClipped,  ///< ‖r_set‖ clipped to the workspace radius: the target will be missed
  kInvalidInput,        ///< non-finite impact or not one of the 82 target areas: x_set unchanged
  kRotationExtended,  ///< φ_set turned past Eq. 6.49a's (≤ phi_reach) to reach the impact: exact
};

[[nodiscard]] const char* to_string(PlanStatus s);

inline constexpr int kMaxPlanStuckDarts = 3;  ///< tracking::kMaxStuckDarts

struct PlanInput {
  Vec2 predicted_impact = Vec2::Zero();  ///< r̂_p = (x̂_p, ŷ_p) [m], robot frame
  model::TargetArea target{model::Ring::kBull, 0};
  /// Darts in the board, in board coordinates (face z = 0): tip and axis (stuck_darts.hpp).
  std::array<model::DartPose, kMaxPlanStuckDarts> stuck{};
  int stuck_count = 0;
  /// The incoming dart's axis at the impact (tip → flights, planner frame; the predicted state's
  /// e_zD). Only used with stuck darts.
  Vec3 incoming_axis = Vec3::UnitZ();
  /// Its velocity at the impact [m/s] (planner frame): its path past the stuck darts is swept
  /// back against it.
  Vec3 incoming_velocity = -Vec3::UnitZ();
};

struct PlanOutput {
  Pose new_set_point = Pose::Zero();  ///< x_set = [x [m], y [m], φ [rad]]
  double phi_p = 0.0;                 ///< accepted polar angle of the impact [rad]
  bool clipped = false;               ///< any clipping (status ≠ kOk)
  /// The board point put on the impact [m]: the area's target point, or the point chosen around
  /// stuck darts.
  Vec2 target_point = Vec2::Zero();
  /// Stuck darts given and no point of the area keeps clearance.margin from them: the point is
  /// the nearest free one around the area (or the least blocked one inside it).
  bool blocked = false;
  /// The smallest gap of the incoming dart's path to a stuck dart's body [m]; +inf without them.
  double gap = 0.0;
};

class RotationPlanner {
 public:
  /// Copies the board geometry (target points) and the robot's workspace limits.
  /// `body`: the dart's (dart.yaml `body`) for the clearance around stuck darts.
  RotationPlanner(const RotationPlannerParams& params, const model::BoardParams& board,
                  const model::RobotParams& robot, const model::DartBody& body = {});

  /// Eq. 6.49–6.50 with workspace clipping. Real-time safe.
  [[nodiscard]] PlanStatus plan(const PlanInput& in, PlanOutput& out);
  /// Whether `target` has a point that a dart arriving at the target point with the board at
  /// home, clearance.arrival_pitch nose-down, can reach clear of the stuck darts (`in`'s target
  /// and stuck darts; its impact and axis are not used): the check before the throw. Leaves the
  /// planner's state alone. Real-time safe.
  [[nodiscard]] bool area_free(const PlanInput& in) const;
  /// A turn of several darts is under way (CatchLoop::run_turn): a dart with no stuck dart in
  /// the board is caught with the board turned to ±phi_max (Eq. 6.49a's sign) on the point of the
  /// area (edge_margin inside) its flights lean towards, so the rest of the area stays free; with
  /// stuck darts the free choice with the widest gap (up to 50 mm) wins over the nearest, leaving
  /// room for the next. Off (default): as above. Real-time safe.
  void set_turn(bool on) { turn_ = on; }
  [[nodiscard]] bool turn() const { return turn_; }
  /// φ_p[0] = 0 (Eq. 6.49b) for a new throw.
  void reset() {
    phi_p_ = 0.0;
    have_choice_ = false;
  }

  [[nodiscard]] const RotationPlannerParams& params() const { return params_; }
  [[nodiscard]] const model::Dartboard& board() const { return board_; }

 private:
  RotationPlannerParams params_;
  model::Dartboard board_;
  double workspace_radius_;
  double workspace_phi_;
  double reach_phi_;  ///< min(robot workspace.phi_max, phi_reach), ≥ workspace_phi_
  model::DartBody body_;
  double phi_p_ = 0.0;
  bool turn_ = false;
  bool have_choice_ = false;  ///< last_point_ / last_phi_ hold the last choice around stuck darts
  Vec2 last_point_ = Vec2::Zero();
  double last_phi_ = 0.0;

  struct Choice {
    Vec2 point = Vec2::Zero();
    double phi = 0.0;
    Vec2 r_set = Vec2::Zero();
    double gap = 0.0;
    bool inside = false;  ///< a point of the area
    bool found = false;
  };
  /// The search around stuck darts (header comment); `phi_nominal` is Eq. 6.49a's φ_set.
  [[nodiscard]] Choice choose(const PlanInput& in, const Vec3& axis, const Vec3& velocity,
                              double phi_nominal, bool use_last) const;
  /// r_set beyond the workspace radius: turns φ_set (up to ±reach_phi_) by as little as brings
  /// it inside, or as near as it comes (kRotationExtended). Real-time safe.
  void reach(const Vec2& rp, const model::TargetPoint& t, double& phi_set, Vec2& r_set,
             PlanStatus& status) const;
  [[nodiscard]] double gap_at(const PlanInput& in, const Vec3& axis, const Vec3& velocity,
                              const Vec2& b, double phi) const;
};

}  // namespace dartcatch::tracking
