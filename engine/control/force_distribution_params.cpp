#include "control/force_distribution_params.hpp"

namespace dartcatch::control {

ForceDistributionParams parse_force_distribution_params(const ConfigNode& node) {
  ForceDistributionParams p{};
  const ConfigNode e = node.child("exact_solver");
  p.exact.max_iterations = static_cast<int>(e.integer("max_iterations", 1, 1000));
  p.exact.tolerance = e.number("tolerance", 1e-15, 1e-3, "1");
  e.reject_unknown_keys();

  const ConfigNode r = node.child("wrench_feasible_workspace");
  p.requirement.acceleration = r.number("acceleration", 0.0, 1000.0, "m/s²");
  p.requirement.moment = r.number("moment", 0.0, 10000.0, "N·m");
  p.requirement.radius = r.number("radius", 0.0, 10.0, "m");
  p.requirement.phi_max = r.number("phi_max", 0.0, 3.2, "rad");
  r.reject_unknown_keys();

  const ConfigNode m = node.child("workspace_map");
  p.map.magnitudes = m.numbers("magnitudes", 1, 16, 0.0, 1e5, "N");
  p.map.desired_tensions = m.numbers("desired_tensions", 1, 8, 0.0, 1e5, "N");
  p.map.extent = m.number("extent", 0.01, 10.0, "m");
  p.map.resolution = m.number("resolution", 1e-4, 1.0, "m");
  m.reject_unknown_keys();
  if (p.map.resolution > p.map.extent) {
    throw node.error("workspace_map.resolution", "must not exceed workspace_map.extent");
  }
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::control
