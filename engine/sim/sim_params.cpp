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
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::sim
