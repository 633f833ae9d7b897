#include "sim/drive_params.hpp"

#include <algorithm>
#include <cmath>

namespace dartcatch::sim {

double DriveParams::torque_limit() const {
  return std::min(peak_torque, torque_constant * max_current);
}

namespace {

bool whole_multiple(double a, double b) {
  const double r = a / b;
  return std::abs(r - std::round(r)) < 1e-9 && std::round(r) >= 1.0;
}

}  // namespace

DriveParams parse_drive_params(const ConfigNode& node, const model::RobotParams& robot,
                               double control_rate, double plant_rate) {
  DriveParams p{};
  p.torque_loop_rate = node.number("torque_loop_rate", 100.0, 1e6, "Hz");
  if (!whole_multiple(p.torque_loop_rate, control_rate)) {
    throw node.error("torque_loop_rate", "must be a whole multiple of controller.yaml's rate");
  }
  if (!whole_multiple(plant_rate, p.torque_loop_rate)) {
    throw node.error("torque_loop_rate", "must divide simulator.yaml's plant_rate");
  }
  p.time_constant = node.number("time_constant", 1e-6, 0.1, "s");
  p.peak_torque = robot.motor_peak_torque;
  p.continuous_torque = robot.motor_continuous_torque;
  p.thermal_time_constant = node.number("thermal_time_constant", 1e-3, 1e4, "s");
  p.torque_constant = node.number("torque_constant", 1e-3, 100.0, "N·m/A");
  p.max_current = node.number("max_current", 1e-3, 1e3, "A");
  p.encoder_counts = node.integer("encoder_counts", 4, 1L << 30);
  p.velocity_filter_time = node.number("velocity_filter_time", 0.0, 0.1, "s");
  p.quick_stop_ramp = node.number("quick_stop_ramp", 1e-3, 1e7, "N·m/s");
  p.boot_time = node.number("boot_time", 0.0, 60.0, "s");
  p.fault_reaction_time = node.number("fault_reaction_time", 0.0, 10.0, "s");
  p.over_torque_time = node.number("over_torque_time", 0.0, 60.0, "s");
  p.max_speed = node.number("max_speed", 1e-3, 1e5, "rad/s");
  p.watchdog_cycles = node.integer("watchdog_cycles", 1, 1000000);
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::sim
