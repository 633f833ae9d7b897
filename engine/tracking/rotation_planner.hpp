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
// (up to 40 mm away), or, if none is free either, the area's point with the largest gap. Within
// clearance.commit_time of the impact the last choice is kept while its path clears at all (a
// late move is not finished at the impact). In a turn (set_turn) the board waits for each dart
// turned (turn_wait_phi, set_wait_phi) and the catch keeps that rotation in place of Eq. 6.49a's.
// Without stuck darts and out of a turn: Eq. 6.49–6.50 exactly as above.
//
// plan() is real-time safe (no allocation, no exceptions). The planner keeps the last accepted
// φ_p and its last choice around stuck darts; reset() restores φ_p[0] = 0 for the next throw.

#include <array>
#include <cstdint>
#include <limits>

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
  /// [s] this close to the impact the last choice is kept while its path clears the stuck darts
  /// at all (gap ≥ 0), not only by the margin: a move begun this late is not finished at the
  /// impact, and a board still moving is what makes a collision. Optional, default 0 (off).
  double commit_time = 0.0;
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
  /// [rad] in a turn of several darts: the board waits for the turn's first dart turned by +this,
  /// for the second by −this and for the third at 0 (turn_wait_phi), and a turn's catch turns
  /// within ±phi_max of that (robot.yaml's workspace.phi_max at most): the stuck darts' flights
  /// lean apart. Optional in the file, default phi_max (±phi_max, the turns of before).
  double turn_phi = 0.0;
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

/// In a turn of several darts, the board's rotation while it waits for the next dart, with
/// `stuck_darts` in the board: +turn_phi for the first, −turn_phi for the second, 0 for the third
/// (each at most robot.yaml's `workspace_phi`). A dart arriving δ nose-down has its flights
/// leaning up by ≈ 129·sin δ mm; turning the board between darts turns the stuck darts' leans
/// with it — at ±90° the first two lean opposite ways when the second arrives, and sideways, away
/// from the third's, when it does. Outside a turn the board waits at home's 0.
[[nodiscard]] double turn_wait_phi(const RotationPlannerParams& params, double workspace_phi,
                                   int stuck_darts);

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
  /// Time from the frame to the predicted impact [s] (clearance.commit_time).
  double time_to_impact = std::numeric_limits<double>::infinity();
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
  /// A turn of several darts is under way (CatchLoop::run_turn): the board waits for each dart
  /// turned to turn_wait_phi (the control stage's target between throws) and the catch keeps
  /// that rotation in place of Eq. 6.49a's, turning only within ±phi_max of it for the
  /// clearance. A dart before the last is caught on the free point of the area (edge_margin
  /// inside) furthest towards where its flights lean and away from where the last one's will
  /// (turn_preference), so the middle stays free; the last dart takes the free choice with the
  /// widest gap (up to 50 mm) over the nearest. Off (default): as above. Real-time safe.
  void set_turn(bool on) { turn_ = on; }
  [[nodiscard]] bool turn() const { return turn_; }
  /// The rotation the board waits at for this throw (the control stage's, which takes
  /// turn_wait_phi only while the board moves anyway or at an arm): a turn's catch keeps it and
  /// turns within ±phi_max of it. Ignored outside a turn. Real-time safe.
  void set_wait_phi(double phi) { wait_ = phi; }
  [[nodiscard]] double wait_phi() const { return turn_ ? wait_ : 0.0; }
  [[nodiscard]] double wait_set() const { return wait_; }  ///< as set, in a turn or not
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
  double robot_phi_;  ///< robot.yaml workspace.phi_max
  model::DartBody body_;
  double phi_p_ = 0.0;
  bool turn_ = false;
  double wait_ = 0.0;         ///< set_wait_phi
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
  /// The search around stuck darts (header comment); `phi_nominal` is Eq. 6.49a's φ_set (in a
  /// turn the board's waiting rotation), the rotations tried lie within ±phi_max of `centre`.
  [[nodiscard]] Choice choose(const PlanInput& in, const Vec3& axis, const Vec3& velocity,
                              double phi_nominal, double centre, bool use_last) const;
  /// r_set beyond the workspace radius: turns φ_set (up to ±limit) by as little as brings
  /// it inside, or as near as it comes (kRotationExtended). Real-time safe.
  void reach(const Vec2& rp, const model::TargetPoint& t, double limit, double& phi_set,
             Vec2& r_set, PlanStatus& status) const;
  /// In a turn, where a dart before the last is placed, the board turned by φ: along where its
  /// flights lean (the world's up in the board's coordinates), and against where the last dart's
  /// will lean at its waiting rotation — the middle of the area stays free for the last.
  [[nodiscard]] Vec2 turn_preference(double phi) const;
  [[nodiscard]] double gap_at(const PlanInput& in, const Vec3& axis, const Vec3& velocity,
                              const Vec2& b, double phi) const;
};

}  // namespace dartcatch::tracking
