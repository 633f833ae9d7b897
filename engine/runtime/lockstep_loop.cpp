#include "runtime/lockstep_loop.hpp"

#include <cmath>

namespace dartcatch::runtime {

LockstepLoop::LockstepLoop(const config::Config& config, sim::PlantKind plant)
    : chain_(config),
      plant_(sim::make_plant(plant, config.robot, config.simulator)),
      dt_(config.controller.sample_time),
      substeps_(static_cast<int>(std::lround(config.simulator.plant_rate * dt_))) {
  reset();
}

void LockstepLoop::reset(const Pose& pose) {
  plant_->reset(pose);
  chain_.rest_at(pose);
  chain_.controller().calibrate(pose, plant_->motor_angle());
  cycle_ = 0;
  record_ = CycleRecord{};
}

const CycleRecord& LockstepLoop::step(const Pose& target) {
  const MotionStep& ms = chain_.plan(target);
  const CycleRecord& r =
      step_setpoint({ms.shaped.position, ms.shaped.velocity, ms.shaped.acceleration});
  record_.otg = ms.otg_status;
  record_.setpoint_at_rest = ms.at_rest;
  return r;
}

const CycleRecord& LockstepLoop::step_setpoint(const control::ControllerSetpoint& setpoint) {
  record_.time = static_cast<double>(cycle_++) * dt_;
  const control::ControllerMeasurement m{plant_->motor_angle(), plant_->motor_velocity()};
  record_.status = chain_.control(setpoint, m, record_.control);
  plant_->advance(record_.control.torque, substeps_);
  record_.true_pose = plant_->pose();
  record_.plant_force = plant_->cable_force();
  record_.frame_displacement = plant_->frame_displacement();
  record_.otg = motion::OtgStatus::kFinished;
  record_.setpoint_at_rest = true;
  return record_;
}

}  // namespace dartcatch::runtime
