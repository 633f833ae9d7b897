#pragma once
// Simulated CiA 402 servo drives in cyclic synchronous torque mode (issue 5, "Drives";
// docs/drive-bus.md): per axis the device state machine driven by the controlword and reported
// in the statusword, a first-order torque loop with torque and current limits, a quantising
// encoder with a filtered velocity estimate, and the faults over-torque, over-speed and lost
// communication (watchdog), which can also be injected on command.
//
// Timing: the controlword and the target torque are taken once per control cycle (as a drive
// latches its RxPDO at the SYNC event); the torque loop, the limits, the fault timers and the
// encoder run at torque_loop_rate. DriveSet steps six drives with a RobotPlant: per torque-loop
// tick it applies the actual torques for plant_rate/torque_loop_rate plant steps and samples
// the motor angles.
//
// Real-time safe after construction: no allocation, no exceptions, no I/O (except
// parse_fault_command, which is for the command line).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "common/cia402.hpp"
#include "common/types.hpp"
#include "sim/drive_params.hpp"
#include "sim/robot_plant.hpp"

namespace dartcatch::sim {

enum class Fault : std::uint8_t {
  kNone,
  kOverTorque,     ///< target beyond peak_torque for longer than over_torque_time (0x8311)
  kOverSpeed,      ///< |velocity estimate| > max_speed (0x8400)
  kCommunication,  ///< no new process data for watchdog_cycles control cycles (0x8130)
};

/// The CiA 402 error code 0x603F reported for a fault.
[[nodiscard]] std::uint16_t error_code(Fault f);
[[nodiscard]] const char* to_string(Fault f);

/// A fault to inject: `axis` 0..5 (the command line counts 1..6).
struct FaultCommand {
  int axis = 0;
  Fault fault = Fault::kNone;
};

/// Parses "axis N FAULT" with N in 1..6 and FAULT one of overtorque, overspeed, communication
/// (alias watchdog); words are separated by blanks, case-sensitive. Throws std::invalid_argument
/// with a message that names the bad word and the accepted syntax. Not real-time safe.
[[nodiscard]] FaultCommand parse_fault_command(std::string_view text);

class Cia402Drive {
 public:
  /// Throws std::invalid_argument if the parameters are not usable.
  explicit Cia402Drive(const DriveParams& params);

  /// Power-up with the motor at `motor_angle` [rad]: "not ready to switch on" for boot_time,
  /// then "switch on disabled"; torque 0, no fault.
  void reset(double motor_angle);

  /// Once per control cycle: the process data (`fresh` = new data arrived this cycle; if not,
  /// the last data is held and the watchdog counts). Runs the state machine on the controlword
  /// and accepts or refuses the mode of operation.
  void command(const cia402::RxPdo& rx, bool fresh);

  /// One torque-loop tick of 1/torque_loop_rate: state timers, limits, lag, over-torque.
  /// Returns the actual torque [N·m] the motor produces during the tick.
  double tick();

  /// After the tick: the motor angle [rad] from the plant → encoder counts, velocity
  /// estimate, over-speed check.
  void sample(double motor_angle);

  /// Raises `f` now (fault reaction, then fault), as if the drive had detected it.
  void inject(Fault f);

  [[nodiscard]] cia402::TxPdo feedback() const;
  [[nodiscard]] cia402::State state() const { return state_; }
  [[nodiscard]] Fault fault() const { return fault_; }
  [[nodiscard]] double torque() const { return torque_; }
  [[nodiscard]] std::int8_t mode_display() const { return mode_; }
  [[nodiscard]] bool limited() const { return limited_; }
  [[nodiscard]] bool thermal_warning() const { return thermal_warning_; }
  /// Requests of a mode other than CST that were refused (counted when the request changes).
  [[nodiscard]] long refused_modes() const { return refused_modes_; }
  /// Torque-loop ticks with the demand clipped by the torque or current limit.
  [[nodiscard]] long limited_ticks() const { return limited_ticks_; }
  /// Control cycles without new process data, consecutive.
  [[nodiscard]] long missed_cycles() const { return missed_; }
  /// The RMS torque of the I²t estimate [N·m].
  [[nodiscard]] double rms_torque() const;
  [[nodiscard]] const DriveParams& params() const { return params_; }

 private:
  void enter_fault(Fault f);
  [[nodiscard]] bool power_stage_on() const;

  DriveParams params_;
  double h_;          ///< torque-loop period [s]
  double lag_;        ///< 1 − exp(−h/τ)
  double vel_gain_;   ///< 1 − exp(−h/τ_v)
  double heat_gain_;  ///< 1 − exp(−h/τ_th)
  double limit_;      ///< min(peak, k_t·I_max) [N·m]
  double count_per_rad_;

  cia402::State state_ = cia402::State::kNotReadyToSwitchOn;
  Fault fault_ = Fault::kNone;
  std::int8_t mode_ = cia402::kModeNone;
  std::int8_t last_mode_request_ = cia402::kModeNone;
  bool mode_refused_ = false;
  bool last_fault_reset_bit_ = false;
  double target_ = 0.0;           ///< latched target torque [N·m]
  double quick_stop_from_ = 0.0;  ///< the ramp's current demand [N·m]
  double torque_ = 0.0;           ///< actual torque (lag state) [N·m]
  double timer_ = 0.0;            ///< boot / fault reaction time left [s]
  double over_torque_for_ = 0.0;  ///< [s]
  double mean_square_ = 0.0;      ///< I²t filter [N²·m²]
  bool limited_ = false;
  bool thermal_warning_ = false;
  long refused_modes_ = 0;
  long limited_ticks_ = 0;
  long missed_ = 0;
  std::int64_t counts_ = 0;
  double velocity_ = 0.0;
};

/// Six drives stepping with a plant, one control cycle per advance(). Owns no clock: the
/// caller (a lockstep loop, sim::InProcessDriveBus's user, or dartcatch-sim) decides when a
/// cycle passes. Real-time safe after construction.
class DriveSet {
 public:
  /// `control_rate` [Hz]; `plant_rate` [Hz] (simulator.yaml). Throws std::invalid_argument
  /// unless torque_loop_rate is a whole multiple of the control rate and divides plant_rate.
  DriveSet(const DriveParams& params, double control_rate, double plant_rate);

  /// Power-up of all drives at the plant's current motor angles; feedback sampled.
  void reset(const RobotPlant& plant);
  /// New process data for the next cycle (marks it fresh for the watchdog).
  void write(const cia402::RxArray& rx);
  /// Feedback sampled at the end of the last advance() (or reset()).
  [[nodiscard]] const cia402::TxArray& read() const { return tx_; }
  /// One control cycle: commands, then torque_loop_rate/control_rate ticks of torque loop and
  /// plant_rate/torque_loop_rate plant steps each, then the feedback.
  void advance(RobotPlant& plant);

  void inject(const FaultCommand& c);
  [[nodiscard]] const Cia402Drive& drive(int axis) const;
  /// Torques the motors produced in the last tick [N·m] (torque_gain × the drives' torque).
  [[nodiscard]] const CableVector& torque() const { return torque_; }
  [[nodiscard]] long cycles() const { return cycles_; }
  [[nodiscard]] int ticks_per_cycle() const { return ticks_per_cycle_; }
  [[nodiscard]] int plant_steps_per_tick() const { return steps_per_tick_; }

 private:
  std::array<Cia402Drive, cia402::kAxes> drives_;
  int ticks_per_cycle_;
  int steps_per_tick_;
  double torque_gain_;  ///< DriveParams::torque_gain (a world's torque-constant deviation)
  cia402::RxArray rx_{};
  cia402::TxArray tx_{};
  bool fresh_ = false;
  CableVector torque_ = CableVector::Zero();
  long cycles_ = 0;
};

}  // namespace dartcatch::sim
