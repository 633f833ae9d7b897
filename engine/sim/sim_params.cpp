#include "sim/sim_params.hpp"

#include <cmath>

namespace dartcatch::sim {

SimParams parse_sim_params(const ConfigNode& node, double control_rate) {
  SimParams p{};
  p.plant_rate = node.number("plant_rate", control_rate, 1e6, "Hz");
  const double ratio = p.plant_rate / control_rate;
  if (std::abs(ratio - std::round(ratio)) > 1e-9) {
    throw node.error("plant_rate", "must be a whole multiple of controller.yaml's rate");
  }
  p.initial_pretension = node.number("initial_pretension", 1.0, 1000.0, "N");

  const ConfigNode c = node.child("cables");
  p.cables.axial_stiffness = c.number("axial_stiffness", 1e3, 1e8, "N");
  p.cables.damping_time = c.number("damping_time", 0.0, 1e-2, "s");
  c.reject_unknown_keys();

  const ConfigNode w = node.child("winch_friction");
  p.winch.viscous = w.number("viscous", 0.0, 1.0, "N·m·s/rad");
  p.winch.coulomb = w.number("coulomb", 0.0, 1.0, "N·m");
  p.winch.smoothing = w.number("smoothing", 1e-4, 10.0, "rad/s");
  w.reject_unknown_keys();

  const ConfigNode f = node.child("surface_friction");
  p.friction.static_force = f.number("static_force", 0.0, 1000.0, "N");
  p.friction.coulomb_force = f.number("coulomb_force", 0.0, 1000.0, "N");
  p.friction.viscous = f.number("viscous", 0.0, 1e4, "N·s/m");
  p.friction.static_torque = f.number("static_torque", 0.0, 1000.0, "N·m");
  p.friction.coulomb_torque = f.number("coulomb_torque", 0.0, 1000.0, "N·m");
  p.friction.viscous_torque = f.number("viscous_torque", 0.0, 1e3, "N·m·s/rad");
  p.friction.bristle_stiffness = f.number("bristle_stiffness", 1e3, 1e9, "N/m");
  p.friction.bristle_torsion_stiffness =
      f.number("bristle_torsion_stiffness", 10.0, 1e8, "N·m/rad");
  p.friction.stick_velocity = f.number("stick_velocity", 1e-7, 0.1, "m/s");
  f.reject_unknown_keys();
  if (p.friction.coulomb_force > p.friction.static_force) {
    throw f.error("coulomb_force", "must not exceed static_force");
  }
  if (p.friction.coulomb_torque > p.friction.static_torque) {
    throw f.error("coulomb_torque", "must not exceed static_torque");
  }

  const ConfigNode m = node.child("frame");
  p.frame.frequency = m.number("frequency", 0.1, 1000.0, "Hz");
  p.frame.damping = m.number("damping", 0.0, 1.0, "1");
  p.frame.modal_mass = m.number("modal_mass", 0.1, 1e5, "kg");
  m.reject_unknown_keys();
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::sim
