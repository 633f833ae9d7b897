#pragma once
// Parameters of the simulated robot (resources/config/simulator.yaml).

#include "common/config_node.hpp"

namespace dartcatch::sim {

struct SimParams {
  double plant_rate;  ///< integration rate of the plant [Hz] (≥ the control rate, whole multiple)
};

/// Reads simulator.yaml; `control_rate` [Hz] is controller.yaml's `rate` (the plant rate must be
/// a whole multiple of it). Throws ConfigError naming file, key and range.
[[nodiscard]] SimParams parse_sim_params(const ConfigNode& node, double control_rate);

}  // namespace dartcatch::sim
