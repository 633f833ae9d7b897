#pragma once
// Parameters of the simulated CiA 402 servo drives (resources/config/drives.yaml, section
// `drive`): torque loop, limits, encoder, fault thresholds. Defaults from
// shared/spec/PARAMETERS.md (peak 6 N·m, continuous 2 N·m; servo torque loop 32 kHz) and
// docs/drive-bus.md. Parsed once at start-up; not real-time code.

#include "common/config_node.hpp"
#include "model/robot_params.hpp"

namespace dartcatch::sim {

struct DriveParams {
  double torque_loop_rate;   ///< rate of the drive's torque loop [Hz] (32 kHz, Sect. 7.1)
  double time_constant;      ///< first-order lag of the torque loop [s]
  double peak_torque;        ///< torque limit [N·m] (robot.yaml winch.peak_torque: 6 N·m)
  double continuous_torque;  ///< rated torque [N·m] (winch.continuous_torque: 2 N·m): I²t warning
  double thermal_time_constant;  ///< filter of the I²t (mean-square torque) estimate [s]
  double torque_constant;        ///< k_t [N·m/A]
  double max_current;            ///< current limit [A]: torque limit k_t·I_max
  long encoder_counts;           ///< encoder resolution [counts/rev]
  double velocity_filter_time;   ///< first-order filter of the differentiated encoder [s]
  double quick_stop_ramp;        ///< torque ramp to zero on quick stop [N·m/s]
  double boot_time;              ///< "not ready to switch on" after power-up [s]
  double fault_reaction_time;    ///< "fault reaction active" before "fault" [s]
  double over_torque_time;       ///< command beyond peak_torque for longer than this → fault [s]
  double max_speed;              ///< |motor speed| above this → over-speed fault [rad/s]
  long watchdog_cycles;          ///< no new process data for more control cycles → fault
  /// Truth only (a simulated world's torque-constant deviation, sim::make_truth; drives.yaml
  /// has no such key): the motor produces torque_gain × the drive's torque [1].
  double torque_gain = 1.0;

  /// The effective torque limit min(peak, k_t·I_max) [N·m].
  [[nodiscard]] double torque_limit() const;
};

/// Reads the `drive` section of drives.yaml; the motor's peak and continuous torque come from
/// robot.yaml (`robot`, one place for them). `control_rate` [Hz] (controller.yaml) and
/// `plant_rate` [Hz] (simulator.yaml): the torque loop rate must be a whole multiple of the
/// control rate and divide the plant rate. Throws ConfigError naming file, key and range.
[[nodiscard]] DriveParams parse_drive_params(const ConfigNode& node,
                                             const model::RobotParams& robot, double control_rate,
                                             double plant_rate);

}  // namespace dartcatch::sim
