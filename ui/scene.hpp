#pragma once
// SceneFrame: what the board views draw, in the robot frame (x right, y up, z towards the thrower,
// metres; thesis Sect. 2.1 and board.yaml). Filled from one engine snapshot by make_scene(); the
// views only draw it. Drawing geometry only (cable tangent points on the drum), no physics.

#include <array>
#include <optional>

#include "common/types.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
#include "runtime/engine_api.hpp"

namespace dartcatch::ui {

inline constexpr int kMaxRawMarkers = 32;
inline constexpr int kMaxPathPoints = 64;

/// The views draw the winch drum and the anchors this far behind the board face, keeping their
/// relative heights (groove_z, anchor_z of robot.yaml): in robot.yaml the groove planes lie at
/// 0…50 mm, which would put the cables in front of the face at z_p = 0. [m]
inline constexpr double kDrumDepth = -0.07;

struct SceneFrame {
  Pose board_pose = Pose::Zero();      ///< x̂: estimated EE pose [m, m, rad]
  Pose board_setpoint = Pose::Zero();  ///< shaped set-point [m, m, rad]
  bool show_setpoint = false;
  std::array<Vec3, kNumCables> anchor{};    ///< drawn anchor points A_i [m]
  std::array<Vec3, kNumCables> attach{};    ///< drawn tangent points on the drum [m]
  CableVector force = CableVector::Zero();  ///< τ [N]
  double tau_min = 0.0, tau_max = 1.0;      ///< colour scale: blue at τ_min, red at τ_max [N]
  int raw_count = 0;
  std::array<Vec3, kMaxRawMarkers> raw{};  ///< unassigned camera markers [m]
  bool dart_tracked = false;
  std::array<Vec3, 3> dart{};  ///< the dart's three markers (tip side first) [m]
  int path_count = 0;
  std::array<Vec3, kMaxPathPoints> path{};  ///< predicted flight path [m]
  bool impact_valid = false;
  Vec3 impact = Vec3::Zero();  ///< predicted impact point on the board plane [m]
  bool target_set = false;
  Vec3 target = Vec3::Zero();  ///< the chosen area's target point on the moving board [m]
  std::optional<model::TargetArea> target_area;
  bool has_outcome = false;
  Vec3 outcome = Vec3::Zero();  ///< where the last dart hit [m]
  /// The darts the tracker holds in the board (issue 19), on the estimated board: each its
  /// tip, where its flights begin and where they end [m], and the flights' radius.
  int stuck_count = 0;
  std::array<Vec3, 3> stuck_tip{};
  std::array<Vec3, 3> stuck_flights{};
  std::array<Vec3, 3> stuck_back{};
  double flight_radius = 0.0;
  bool rerun_impact_valid = false;   ///< replay: a re-run's predicted impact (second marker)
  Vec3 rerun_impact = Vec3::Zero();  ///< [m]
  bool rerun_board_valid = false;    ///< replay: the re-run's board (a ghost outline)
  Pose rerun_board = Pose::Zero();   ///< its pose x̂ [m, m, rad]
};

/// Board point p (board coordinates [m]) at EE pose x, on the board face z = z_p.
[[nodiscard]] Vec3 board_to_world(const Pose& x, const Vec2& p, double surface_z);

/// Fills the cable part of `scene` (anchors, tangent points) for pose x.
void set_cable_geometry(SceneFrame& scene, const model::RobotParams& robot, double surface_z,
                        const Pose& x);

/// The scene of one engine snapshot: x̂, x_d, τ*, camera markers, the estimated dart, its
/// predicted path and impact, the target point, the last throw's impact and the darts in the
/// board (`dart`: their length, dart.yaml `body`).
[[nodiscard]] SceneFrame make_scene(const runtime::Snapshot& snapshot,
                                    const model::RobotParams& robot,
                                    const model::BoardParams& board, const model::DartParams& dart);

}  // namespace dartcatch::ui
