#include "ui/scene.hpp"

#include <algorithm>
#include <cmath>

#include "model/cable_robot.hpp"

namespace dartcatch::ui {

Vec3 board_to_world(const Pose& x, const Vec2& p, double surface_z) {
  const Vec2 w = model::board_to_world(x, p);
  return {w.x(), w.y(), surface_z};
}

void set_cable_geometry(SceneFrame& scene, const model::RobotParams& robot, double surface_z,
                        const Pose& x) {
  const model::CableRobot kinematics(robot);
  const double r = robot.disk_radius;
  for (int i = 0; i < kNumCables; ++i) {
    const auto& cable = robot.cables[static_cast<std::size_t>(i)];
    // The tangent point B on the drum from the kinematics' own cable geometry (d = A − C, the
    // planar free length |A − B|): B − C is the radius perpendicular to the free cable, on the
    // side of the winding sense s, B − C = (r/|d|²)·(r·d − s·|A − B|·d⊥).
    const model::CableGeometry g = kinematics.cable_geometry(i, x);
    Vec2 tangent = x.head<2>();
    if (g.planar > 0.0) {
      const Vec2 d_perp(-g.d.y(), g.d.x());
      tangent += (r / g.rho2) * (r * g.d - cable.wrap * g.planar * d_perp);
    }
    scene.anchor[static_cast<std::size_t>(i)] =
        Vec3(cable.anchor.x(), cable.anchor.y(), surface_z + kDrumDepth + cable.anchor_z);
    scene.attach[static_cast<std::size_t>(i)] =
        Vec3(tangent.x(), tangent.y(), surface_z + kDrumDepth + cable.groove_z);
  }
}

SceneFrame make_scene(const runtime::Snapshot& snap, const model::RobotParams& robot,
                      const model::BoardParams& board, const model::DartParams& dart) {
  SceneFrame s;
  const double zp = board.surface_z;
  s.board_pose = snap.board_pose;
  s.board_setpoint = snap.board_shaped_setpoint;
  s.show_setpoint = snap.state != runtime::CatchState::kDisabled;
  set_cable_geometry(s, robot, zp, snap.board_pose);
  s.force = snap.cable_force;
  s.tau_min = snap.force_min;
  s.tau_max = snap.force_max > snap.force_min ? snap.force_max : snap.force_min + 1.0;
  s.raw_count = std::min(snap.raw_marker_count, kMaxRawMarkers);
  for (int i = 0; i < s.raw_count; ++i) s.raw[size_t(i)] = snap.raw_markers[size_t(i)];
  s.dart_tracked = snap.dart_tracked;
  s.dart = snap.dart_markers;
  s.path_count = std::min({snap.path_count, kMaxPathPoints, runtime::kSnapshotPathPoints});
  for (int i = 0; i < s.path_count; ++i) s.path[size_t(i)] = snap.predicted_path[size_t(i)];
  s.impact_valid = snap.impact_valid;
  s.impact = Vec3(snap.predicted_impact.x(), snap.predicted_impact.y(), zp);
  s.target_set = snap.target_set;
  s.target = snap.target_world;
  if (snap.target_set) s.target_area = snap.target;
  s.has_outcome = snap.last_throw.valid;
  s.outcome = board_to_world(snap.board_pose, snap.last_throw.impact_board, zp);
  // The darts in the board: board coordinates (face z = 0) → robot frame on x̂.
  const double c = std::cos(snap.board_pose.z()), sn = std::sin(snap.board_pose.z());
  s.stuck_count = std::clamp(snap.stuck_darts, 0, int(s.stuck_tip.size()));
  for (std::size_t i = 0; i < std::size_t(s.stuck_count); ++i) {
    const model::DartPose& d = snap.stuck[i];
    const Vec3 tip = board_to_world(snap.board_pose, d.tip.head<2>(), zp + d.tip.z());
    const Vec3 axis(c * d.axis.x() - sn * d.axis.y(), sn * d.axis.x() + c * d.axis.y(), d.axis.z());
    s.stuck_tip[i] = tip;
    s.stuck_flights[i] = tip + (dart.body.length - dart.body.flight_length) * axis;
    s.stuck_back[i] = tip + dart.body.length * axis;
  }
  s.flight_radius = dart.body.flight_radius;
  return s;
}

}  // namespace dartcatch::ui
