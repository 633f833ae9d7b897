#pragma once
// Geometry and inertia of the cable robot (thesis ch. 2; defaults in resources/config/robot.yaml,
// proposed in shared/spec/PARAMETERS.md because the thesis gives none).

#include <array>

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::model {

struct CableParams {
  Vec2 anchor;      ///< winch anchor point A in the robot frame (x, y) [m]
  double anchor_z;  ///< z of A [m]
  double groove_z;  ///< z of this cable's groove plane on the EE [m] (offset by h_C per cable)
  int wrap;         ///< s = +1: wound counter-clockwise, s = −1: clockwise (Eq. 2.4)
};

struct RobotParams {
  std::array<CableParams, kNumCables> cables;
  double disk_radius;        ///< r: groove radius of the EE disk [m]
  double spare_length;       ///< l_s [m] (Eq. 2.6)
  double wrap_at_home;       ///< angle each cable is wound around the disk at the home pose [rad]
  double ee_mass;            ///< m_EE [kg]
  double ee_inertia;         ///< I_EE,z [kg·m²]
  double winch_inertia;      ///< I_w [kg·m²] (rotor + drum)
  double winch_ratio;        ///< ν_w = drum radius [m/rad] (Eq. 2.12)
  double gravity;            ///< g [m/s²]
  double motor_peak_torque;  ///< [N·m]
  double motor_continuous_torque;  ///< [N·m]
  double workspace_radius;         ///< reachable |(x_C, y_C)| [m]
  double workspace_phi;            ///< reachable |φ| [rad]
};

/// Reads the `robot` file section; throws ConfigError naming file, key and range.
RobotParams parse_robot_params(const ConfigNode& node);

}  // namespace dartcatch::model
