#include "sim/robot_plant.hpp"

#include "sim/elastic_plant.hpp"
#include "sim/rigid_plant.hpp"

namespace dartcatch::sim {

std::unique_ptr<RobotPlant> make_plant(PlantKind kind, const model::RobotParams& robot,
                                       const SimParams& params) {
  if (kind == PlantKind::kRigid) return std::make_unique<RigidPlant>(robot, params);
  return std::make_unique<ElasticPlant>(robot, params);
}

}  // namespace dartcatch::sim
