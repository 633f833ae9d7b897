#include "model/robot_params.hpp"

#include <cmath>
#include <numbers>

namespace dartcatch::model {

RobotParams parse_robot_params(const ConfigNode& node) {
  RobotParams p{};
  const ConfigNode disk = node.child("end_effector");
  p.disk_radius = disk.number("groove_radius", 0.01, 1.0, "m");
  p.spare_length = disk.number("spare_length", 0.0, 5.0, "m");
  p.wrap_at_home = disk.number("wrap_at_home", 0.0, 20.0 * std::numbers::pi, "rad");
  p.ee_mass = disk.number("mass", 0.1, 100.0, "kg");
  p.ee_inertia = disk.number("inertia_z", 1e-4, 50.0, "kg·m²");
  disk.reject_unknown_keys();

  const ConfigNode winch = node.child("winch");
  p.winch_inertia = winch.number("inertia", 1e-7, 0.1, "kg·m²");
  p.winch_ratio = winch.number("transmission_ratio", 1e-3, 0.5, "m/rad");
  p.motor_peak_torque = winch.number("peak_torque", 0.01, 1000.0, "N·m");
  p.motor_continuous_torque = winch.number("continuous_torque", 0.01, 1000.0, "N·m");
  winch.reject_unknown_keys();
  if (p.motor_continuous_torque > p.motor_peak_torque) {
    throw node.error("winch.continuous_torque", "must not exceed winch.peak_torque");
  }

  const std::vector<ConfigNode> cables = node.list("cables", kNumCables, kNumCables);
  for (std::size_t i = 0; i < cables.size(); ++i) {
    const ConfigNode& c = cables[i];
    const Eigen::Vector3d a = c.vector<3>("anchor", -20.0, 20.0, "m");
    CableParams& cp = p.cables[i];
    cp.anchor = a.head<2>();
    cp.anchor_z = a.z();
    cp.groove_z = c.number("groove_z", -1.0, 1.0, "m");
    const long s = c.integer("wrap", -1, 1);
    if (s == 0) throw c.error("wrap", "must be +1 (counter-clockwise) or -1 (clockwise)");
    cp.wrap = static_cast<int>(s);
    c.reject_unknown_keys();
    if (cp.anchor.norm() <= p.disk_radius) {
      throw c.error("anchor", "lies inside the end-effector disk at the home pose");
    }
  }

  const ConfigNode ws = node.child("workspace");
  p.workspace_radius = ws.number("radius", 0.0, 10.0, "m");
  p.workspace_phi = ws.number("phi_max", 0.0, std::numbers::pi, "rad");
  ws.reject_unknown_keys();
  p.gravity = node.number("gravity", 0.0, 20.0, "m/s²");
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::model
