#include "tracking/observer_params.hpp"

namespace dartcatch::tracking {

ObserverParams parse_observer_params(const ConfigNode& node) {
  ObserverParams p{};
  const ConfigNode a = node.child("assignment");
  p.assignment.distance_tolerance = a.number("distance_tolerance", 1e-4, 0.02, "m");
  p.assignment.acquisition_radius = a.number("acquisition_radius", 0.05, 0.5, "m");
  p.assignment.search_box = a.number("search_box", 0.01, 1.0, "m");
  p.assignment.max_prediction_error = a.number("max_prediction_error", 1e-3, 0.5, "m");
  p.assignment.lost_time = a.number("lost_time", 1e-3, 1.0, "s");
  a.reject_unknown_keys();

  const ConfigNode e = node.child("ekf");
  p.ekf.nominal_rate = e.number("nominal_rate", 10.0, 10000.0, "Hz");
  p.ekf.q_handheld = e.vector<10>("q_handheld", 0.0, 1e6, "units of z²");
  p.ekf.q_airborne = e.vector<10>("q_airborne", 0.0, 1e6, "units of z²");
  p.ekf.r_mk = e.number("r_mk", 1e-9, 1e3, "m");
  p.ekf.axis_scale = e.vector<3>("axis_scale", 1e-3, 1e3, "1");
  p.ekf.default_residual = e.number("default_residual", 1e-6, 0.1, "m");
  p.ekf.min_residual = e.number("min_residual", 1e-7, 0.1, "m");
  p.ekf.missing_residual = e.number("missing_residual", 1.0, 1e12, "m");
  p.ekf.p_initial = e.number("p_initial", 1e-6, 1e12, "units of z²");
  p.ekf.p_airborne = e.number("p_airborne", 1e-6, 1e12, "units of z²");
  p.ekf.max_dt = e.number("max_dt", 1e-3, 1.0, "s");
  p.ekf.max_innovation = e.number("max_innovation", 1e-3, 1.0, "m");
  p.ekf.complete_after_reset = static_cast<int>(e.integer("complete_after_reset", 0, 100));
  p.ekf.max_nis = e.number("max_nis", 0.0, 1e12, "1");
  e.reject_unknown_keys();
  if (p.ekf.min_residual > p.ekf.default_residual) {
    throw e.error("min_residual", "must not exceed default_residual");
  }

  const ConfigNode t = node.child("throw_detection");
  p.throw_detection.arm_z = t.number("arm_z", -1.0, 5.0, "m");
  p.throw_detection.airborne_z = t.number("airborne_z", -1.0, 5.0, "m");
  p.throw_detection.min_speed = t.number("min_speed", 0.0, 50.0, "m/s");
  p.throw_detection.valid_z = t.number("valid_z", -1.0, 5.0, "m");
  p.throw_detection.valid_travel = t.number("valid_travel", 0.0, 2.0, "m");
  p.throw_detection.impact_margin = t.number("impact_margin", 0.0, 0.5, "m");
  t.reject_unknown_keys();
  if (p.throw_detection.arm_z < p.throw_detection.airborne_z) {
    throw t.error("arm_z", "must not be below airborne_z");
  }

  const ConfigNode k = node.child("tracker");
  p.tracker.max_tracks = static_cast<int>(k.integer("max_tracks", 1, 4));
  p.tracker.restart_after_rejections =
      static_cast<int>(k.integer("restart_after_rejections", 0, 1000));
  k.reject_unknown_keys();
  p.board = parse_board_pose_params(node.child("board"));
  p.stuck = parse_stuck_dart_params(node.child("stuck"));
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::tracking
