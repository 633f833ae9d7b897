#include "calibration/commissioning_rig.hpp"

#include <stdexcept>
#include <string>

namespace dartcatch::calibration {

CommissioningRig::CommissioningRig(const config::Config& config, const sim::World& world,
                                   std::uint64_t seed)
    : world_(config, sim::PlantKind::kElastic, "amateur", seed, world),
      master_(config.drives.encoder_counts),
      chain_(config),
      target_(config.runtime.home),
      camera_rate_(config.camera.rate) {
  // Homing: the encoders read at the known home pose (as ControlStage::reset).
  master_.feedback(world_.feedback());
  chain_.controller().calibrate(target_, master_.motor_angle());
  chain_.rest_at(target_);
}

void CommissioningRig::cycle(const Pose& target, bool shaped, bool enable) {
  const double t = world_.time();
  master_.feedback(world_.feedback());
  if (!shaped) chain_.bypass_shaper();
  (void)chain_.plan(target, shaped);
  const control::ControlStatus status =
      chain_.control({master_.motor_angle(), master_.motor_velocity()}, out_);
  if (status == control::ControlStatus::kFault || out_.mode != control::ControlMode::kTracking) {
    throw std::runtime_error("the controller stopped the test move (" +
                             std::string(control::to_string(out_.reason)) + ")");
  }
  cia402::RxArray rx{};
  master_.command(enable, out_.torque, rx);
  rec_.fk.push_back({t, out_.pose});
  rec_.setpoint.push_back({t, out_.setpoint.position});
  world_.advance(rx);
  while (const CameraFrame* f = world_.next_arrived_frame()) rec_.frames.push_back(*f);
}

void CommissioningRig::enable(double settle) {
  const double limit = time() + 2.0;
  while (!master_.all_enabled()) {
    cycle(target_, true, true);
    if (master_.any_fault() || time() > limit) {
      throw std::runtime_error("the drives did not enable");
    }
  }
  hold(settle);
}

void CommissioningRig::hold(double seconds) {
  const double end = time() + seconds;
  while (time() < end) cycle(target_, true, true);
}

double CommissioningRig::move_to(const Pose& target, bool shaped, double hold_seconds) {
  target_ = target;
  const double limit = time() + 30.0;
  do {
    cycle(target_, shaped, true);
    if (time() > limit) throw std::runtime_error("the test move did not come to rest in 30 s");
  } while (!chain_.step().at_rest);
  const double rest = time();
  hold(hold_seconds);
  return rest;
}

}  // namespace dartcatch::calibration
