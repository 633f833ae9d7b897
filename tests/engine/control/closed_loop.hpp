#pragma once
// Closed-loop statistics over runtime::LockstepLoop (controller at 8 kHz, the rigid plant of
// Eq. 2.17 at 32 kHz) for the controller tests.

#include <functional>
#include <vector>

#include "runtime/lockstep_loop.hpp"
#include "support/test_config.hpp"

namespace dartcatch::test {

struct LoopStats {
  double max_position_error = 0.0;  ///< max over time of ‖(e_x, e_y)‖ (true pose − x_d) [m]
  double max_angle_error = 0.0;     ///< [rad]
  double min_cable_force = 1e9, max_cable_force = -1e9;  ///< commanded τ* [N]
  double min_plant_force = 1e9;                          ///< τ in the plant's cables [N]
  double max_torque = 0.0;                               ///< |T| [N·m]
  int fallbacks = 0, faults = 0;

  void add(const runtime::CycleRecord& r) {
    const Pose e = r.true_pose - r.control.setpoint.position;
    max_position_error = std::max(max_position_error, e.head<2>().norm());
    max_angle_error = std::max(max_angle_error, std::abs(e.z()));
    min_cable_force = std::min(min_cable_force, r.control.cable_force.minCoeff());
    max_cable_force = std::max(max_cable_force, r.control.cable_force.maxCoeff());
    min_plant_force = std::min(min_plant_force, r.plant_force.minCoeff());
    max_torque = std::max(max_torque, r.control.torque.cwiseAbs().maxCoeff());
    fallbacks += r.status == control::ControlStatus::kFallback;
    faults += r.status == control::ControlStatus::kFault;
  }
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const config::Config& cfg = shipped_config()) : loop_(cfg) {}

  /// Runs `cycles` cycles with setpoint(k) as the set-point of cycle k.
  LoopStats run(int cycles, const std::function<control::ControllerSetpoint(int)>& setpoint,
                std::vector<runtime::CycleRecord>* trace = nullptr) {
    LoopStats s;
    for (int k = 0; k < cycles; ++k) {
      const runtime::CycleRecord& r = loop_.step_setpoint(setpoint(k));
      s.add(r);
      if (trace) trace->push_back(r);
    }
    return s;
  }
  /// Runs `cycles` cycles towards `target` through the trajectory generator.
  LoopStats move(int cycles, const Pose& target,
                 std::vector<runtime::CycleRecord>* trace = nullptr) {
    LoopStats s;
    for (int k = 0; k < cycles; ++k) {
      const runtime::CycleRecord& r = loop_.step(target);
      s.add(r);
      if (trace) trace->push_back(r);
    }
    return s;
  }

  control::Controller& controller() { return loop_.controller(); }
  sim::RobotPlant& plant() { return loop_.plant(); }
  runtime::LockstepLoop& loop() { return loop_; }
  double dt() const { return loop_.sample_time(); }

 private:
  runtime::LockstepLoop loop_;
};

}  // namespace dartcatch::test
