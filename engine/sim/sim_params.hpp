#pragma once
// Parameters of the simulated robot (resources/config/simulator.yaml): the full-fidelity plant of
// sim::Plant — elastic cables, winch friction, stick-slip friction on the guiding surface and the
// frame's sideways mode — and its integration rate. Defaults from shared/spec/PARAMETERS.md,
// calibrated against the thesis where it gives figures (docs/simulator.md).

#include "common/config_node.hpp"

namespace dartcatch::sim {

struct CableModel {
  double axial_stiffness;  ///< EA [N]; a cable of unstretched length u has stiffness EA/u
  double damping_time;     ///< β [s]: axial damping c = β·EA/u (stiffness-proportional)
};

struct WinchFriction {
  double viscous;    ///< [N·m·s/rad]
  double coulomb;    ///< [N·m], smoothed over |ξ̇| < smoothing
  double smoothing;  ///< [rad/s]
};

/// Stick-slip friction of the EE on its guiding surface (translation isotropic in the plane,
/// rotation separately): sticking is a stiff, damped bristle that breaks away above the static
/// limit; sliding is Coulomb + viscous; it sticks again when the sliding speed falls below
/// stick_velocity (or reverses).
struct SurfaceFriction {
  double static_force;               ///< break-away force [N]
  double coulomb_force;              ///< sliding force [N]
  double viscous;                    ///< [N·s/m]
  double static_torque;              ///< [N·m]
  double coulomb_torque;             ///< [N·m]
  double viscous_torque;             ///< [N·m·s/rad]
  double bristle_stiffness;          ///< [N/m]
  double bristle_torsion_stiffness;  ///< [N·m/rad]
  double stick_velocity;  ///< [m/s]; the rotation uses stick_velocity / groove radius [rad/s]
};

/// The frame's dominant sideways mode (thesis Sect. 7.3, Eq. 5.5/7.5), driven by the reaction
/// forces of the cables and of the guiding surface.
struct FrameMode {
  double frequency;   ///< f_0 = ω_0/2π [Hz]
  double damping;     ///< ζ [1]
  double modal_mass;  ///< [kg]
};

struct SimParams {
  double plant_rate;  ///< integration rate of the plant [Hz] (whole multiple of the control rate)
  double initial_pretension;  ///< cable tension the plant starts with at rest [N]
  CableModel cables;
  WinchFriction winch;
  SurfaceFriction friction;
  FrameMode frame;
};

/// Reads simulator.yaml; `control_rate` [Hz] is controller.yaml's `rate` (the plant rate must be
/// a whole multiple of it). Throws ConfigError naming file, key and range.
[[nodiscard]] SimParams parse_sim_params(const ConfigNode& node, double control_rate);

}  // namespace dartcatch::sim
