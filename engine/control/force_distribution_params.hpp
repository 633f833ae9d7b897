#pragma once
// Parameters of the cable force distribution (thesis Sect. 3.1), of the wrench-feasible workspace
// requirement and of the workspace maps (Fig. 3.2/3.3). Defaults in
// resources/config/force_distribution.yaml. The force limits themselves live in ForceLimits
// (controller.yaml).

#include <vector>

#include "common/config_node.hpp"

namespace dartcatch::control {

struct ExactSolverParams {
  int max_iterations;  ///< dual active-set steps before the enumeration fallback [1]
  double tolerance;    ///< bound tolerance relative to max(τ_max − τ_min) [1]
};

/// Every pose with |(x_C, y_C)| ≤ radius and |φ| ≤ phi_max must produce every wrench
/// g + m_EE·a, ‖a‖ ≤ acceleration, combined with any |M_z| ≤ moment.
struct WorkspaceRequirement {
  double acceleration;  ///< [m/s²]
  double moment;        ///< [N·m]
  double radius;        ///< [m]
  double phi_max;       ///< [rad]
};

/// Defaults of `dartcatch-cli workspace-map`.
struct WorkspaceMapParams {
  std::vector<double> magnitudes;        ///< f_d of Eq. 3.8 [N]
  std::vector<double> desired_tensions;  ///< τ_d, one figure each [N]
  double extent;                         ///< grid covers [−extent, extent]² [m]
  double resolution;                     ///< grid step [m]
};

struct ForceDistributionParams {
  ExactSolverParams exact;
  WorkspaceRequirement requirement;
  WorkspaceMapParams map;
};

/// Reads resources/config/force_distribution.yaml; throws ConfigError naming file, key, range.
ForceDistributionParams parse_force_distribution_params(const ConfigNode& node);

}  // namespace dartcatch::control
