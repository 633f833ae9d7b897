#include "control/controller_params.hpp"

namespace dartcatch::control {

Matrix3 ControllerParams::kp_matrix() const { return Vec3(kp, kp, kp_phi).asDiagonal(); }
Matrix3 ControllerParams::kd_matrix() const { return Vec3(kd, kd, kd_phi).asDiagonal(); }

ControllerParams parse_controller_params(const ConfigNode& node) {
  ControllerParams p{};
  p.sample_time = 1.0 / node.number("rate", 100.0, 100000.0, "Hz");
  const ConfigNode g = node.child("gains");
  p.kp = g.number("kp", 0.0, 1e7, "N/m");
  p.kd = g.number("kd", 0.0, 1e5, "N·s/m");
  p.kp_phi = g.number("kp_phi", 0.0, 1e6, "N·m/rad");
  p.kd_phi = g.number("kd_phi", 0.0, 1e4, "N·m·s/rad");
  g.reject_unknown_keys();
  const ConfigNode f = node.child("cable_forces");
  p.forces.tau_min = f.number("min", 0.0, 10000.0, "N");
  p.forces.tau_max = f.number("max", 0.0, 10000.0, "N");
  p.forces.tau_d = f.number("desired", 0.0, 10000.0, "N");
  p.forces.margin = f.number("margin", 0.0, 10000.0, "N");
  p.forces.winch_inertia_reserve = f.number("winch_inertia_reserve", 0.0, 10.0, "1");
  p.forces.approach_time = f.number("approach_time", 0.0, 1.0, "s");
  f.reject_unknown_keys();
  if (p.forces.tau_min >= p.forces.tau_max) {
    throw node.error("cable_forces.min", "must be below cable_forces.max");
  }
  if (p.forces.tau_min + p.forces.margin >= p.forces.tau_max) {
    throw node.error("cable_forces.margin",
                     "cable_forces.min + margin must be below cable_forces.max");
  }
  if (p.forces.tau_d < p.forces.tau_min || p.forces.tau_d > p.forces.tau_max) {
    throw node.error("cable_forces.desired",
                     "must lie within [cable_forces.min, cable_forces.max]");
  }
  if (node.has("friction_compensation")) {  // optional: configurations from before it lack it
    const ConfigNode c = node.child("friction_compensation");
    p.friction.force = c.number("force", 0.0, 1000.0, "N");
    p.friction.torque = c.number("torque", 0.0, 1000.0, "N·m");
    p.friction.width = c.number("width", 1e-6, 0.01, "m");
    p.friction.angular_width = c.number("angular_width", 1e-6, 0.1, "rad");
    c.reject_unknown_keys();
  }
  const ConfigNode s = node.child("safety");
  p.stop_deceleration = s.number("stop_deceleration", 0.1, 1000.0, "m/s²");
  p.stop_angular_deceleration = s.number("stop_angular_deceleration", 0.1, 10000.0, "rad/s²");
  p.stop_jerk = s.number("stop_jerk", 1.0, 1e6, "m/s³");
  p.stop_angular_jerk = s.number("stop_angular_jerk", 1.0, 1e7, "rad/s³");
  p.max_position_error = s.number("max_position_error", 1e-4, 1.0, "m");
  p.max_angle_error = s.number("max_angle_error", 1e-4, 3.2, "rad");
  s.reject_unknown_keys();
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::control
