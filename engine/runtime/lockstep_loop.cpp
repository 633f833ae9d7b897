#include "runtime/lockstep_loop.hpp"

#include <cmath>

namespace dartcatch::runtime {

LockstepLoop::LockstepLoop(const config::Config& config, sim::PlantKind plant)
    : otg_(config.motion),
      shaper_(config.shaper),
      controller_(config.robot, config.controller, config.force_distribution.exact),
      plant_(sim::make_plant(plant, config.robot, config.simulator)),
      dt_(config.controller.sample_time),
      substeps_(static_cast<int>(std::lround(config.simulator.plant_rate * dt_))) {
  reset();
}

void LockstepLoop::reset(const Pose& pose) {
  plant_->reset(pose);
  motion::TrajectoryPoint rest;
  rest.position = pose;
  otg_.reset(rest);
  shaper_.reset(rest);
  controller_.calibrate(pose, plant_->motor_angle());
  cycle_ = 0;
  record_ = CycleRecord{};
}

const CycleRecord& LockstepLoop::step(const Pose& target) {
  motion::TrajectoryPoint p;
  const motion::OtgStatus otg = otg_.step(target, p);
  const motion::TrajectoryPoint& shaped = shaper_.step(p);
  const CycleRecord& r = step_setpoint({shaped.position, shaped.velocity, shaped.acceleration});
  record_.otg = otg;
  record_.setpoint_at_rest = otg == motion::OtgStatus::kFinished && shaper_.at_rest();
  return r;
}

const CycleRecord& LockstepLoop::step_setpoint(const control::ControllerSetpoint& setpoint) {
  record_.time = static_cast<double>(cycle_++) * dt_;
  const control::ControllerMeasurement m{plant_->motor_angle(), plant_->motor_velocity()};
  record_.status = controller_.step(setpoint, m, record_.control);
  plant_->advance(record_.control.torque, substeps_);
  record_.true_pose = plant_->pose();
  record_.plant_force = plant_->cable_force();
  record_.frame_displacement = plant_->frame_displacement();
  record_.otg = motion::OtgStatus::kFinished;
  record_.setpoint_at_rest = true;
  return record_;
}

}  // namespace dartcatch::runtime
