#pragma once
// The catch state machine (issue 6): which state the system is in, which operator commands it
// accepts, where the board should go, and when a watchdog stops it.
//
//   disabled ─enable→ enabling ─drives on→ ready ─arm→ armed ─dart in hand→ tracking
//   tracking ─throw detected→ catching ─impact (or impact_timeout)→ hold ─hold_time→ returning
//   returning ─at home→ ready;   armed/tracking ─disarm→ ready;   catching ─disarm→ returning
//   any state ─emergency stop / controller safety reaction / watchdog→ fault
//   fault ─reset (stop complete, drives healthy)→ disabled;   ready/enabling ─disable→ disabled
//   any state with the drives on ─shutdown→ fault (kShutdown) ─stop complete→ disabled
//
// Every fault is a category-1 stop (IEC 60204-1 §9.2.2, StopPhase): entered from a state with
// the drives commanded on (ready … returning), the controller's stop ramp (Sect. 3.2)
// decelerates the board with the cables tensioned (kDecelerating); once the ramp is done and the
// measured board is at rest, or after stop.max_time, the drives are disabled and their brakes
// hold the winches (kDrivesOff). Entered from disabled or enabling, the drives go off at once;
// nothing is ever enabled by a stop. With the drive bus lost nothing commanded arrives: the
// drives go off at once (the drives' own watchdog has stopped them).
//
// Watchdogs, each with its reaction (all a category-1 stop as above; a faulted drive's winch is
// held by its brake):
//   camera silent for camera_timeout while armed/tracking/catching → fault kCameraSilent;
//   no valid drive data for drive_timeout_cycles → fault kDriveCommLost;
//   a drive in CiA 402 fault → fault kDriveFault;
//   max_consecutive_overruns control overruns in a row → fault kOverruns;
//   drives not enabled within enable_timeout → fault kEnableTimeout;
//   no operator heartbeat for operator_timeout while armed/tracking/catching → kOperatorHeartbeat.
//
// step() is called once per control cycle with what the cycle observed; it is real-time safe
// (no allocation, no exceptions, no locks). Commands are applied by the control thread too
// (the front end queues them), so no synchronisation is needed here.

#include <array>
#include <cstdint>

#include "control/controller.hpp"
#include "model/dartboard.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/runtime_params.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::runtime {

enum class OperatorCommand : std::uint8_t {
  kEnable,
  kDisable,
  kArm,
  kDisarm,
  kEmergencyStop,
  kResetFault,
  kShutdown,  ///< the engine stops: category-1 stop, then disabled (not a fault afterwards)
};
[[nodiscard]] const char* to_string(OperatorCommand c);

/// What one control cycle observed (inputs of the state machine).
struct SupervisorInput {
  double time = 0.0;            ///< [s]
  bool drives_enabled = false;  ///< all six drives in "operation enabled"
  bool drive_fault = false;     ///< any drive in CiA 402 fault
  int drive_fault_axis = -1;    ///< first faulted axis (0…5)
  int cycles_without_drive_data = 0;
  int consecutive_overruns = 0;
  double last_frame_time = -1.0;  ///< arrival of the last camera frame [s], < 0: none yet
  control::ControlMode control_mode = control::ControlMode::kTracking;
  control::SafetyReason control_reason = control::SafetyReason::kNone;  ///< latched
  bool operator_silent = false;  ///< no front-end heartbeat for watchdog.operator_timeout
  Pose pose = Pose::Zero();      ///< x̂
  Pose velocity = Pose::Zero();  ///< ẋ̂ (stop complete: at rest)
  bool setpoint_at_rest = true;  ///< OTG finished and shaper at rest
  // The tracker's newest output this cycle (if a frame was processed).
  bool frame_processed = false;
  tracking::TrackerStatus tracker_status = tracking::TrackerStatus::kNoDart;
  std::uint32_t tracker_events = 0;
  bool set_point_valid = false;
  Pose set_point = Pose::Zero();
  double predicted_impact_time = 0.0;  ///< absolute [s] (capture time + time to impact)
  /// The rotation the board should wait at for the next throw [rad] (a turn's next dart,
  /// tracking::turn_wait_phi; 0 outside a turn). Taken while disabled, returning after a throw
  /// and armed before it; in ready only at an arm (the player may be at the board pulling darts;
  /// the control stage does not lower it for pulled darts either).
  double wait_phi = 0.0;
};

/// Timing marks of the current throw (absolute times [s], < 0 = not reached).
struct ThrowTiming {
  double detected = -1.0;
  double first_prediction = -1.0;
  double impact = -1.0;
  double predicted_impact = -1.0;
};

/// What the cycle should do (outputs of the state machine).
struct SupervisorOutput {
  CatchState state = CatchState::kDisabled;
  bool state_changed = false;
  Pose target = Pose::Zero();               ///< where the trajectory generator goes
  bool drives_on = false;                   ///< command the CiA 402 enable sequence
  StopPhase stop_phase = StopPhase::kNone;  ///< the category-1 stop of a fault
  bool request_stop = false;                ///< start the controller's controlled stop this cycle
  control::SafetyReason stop_reason = control::SafetyReason::kNone;
  bool clear_controller_fault = false;  ///< leave the controller's kStopped (reset)
  bool reset_tracker = false;           ///< forget tracks (disarm, new throw)
  bool throw_finished = false;          ///< hold → returning this cycle: ThrowTiming complete
  /// The rotation the board waits at, added to home's φ in the target between throws
  /// (SupervisorInput::wait_phi as last taken) [rad].
  double wait_phi = 0.0;
};

class CatchSupervisor {
 public:
  explicit CatchSupervisor(const CatchParams& params);

  /// Applies an operator command now; refused (with the reason in `why`, a static string) where
  /// the state machine does not allow it. An arm from ready takes `wait_phi`, the rotation the
  /// board waits at for the throw (SupervisorInput::wait_phi). Real-time safe.
  [[nodiscard]] CommandResult::Kind command(OperatorCommand c, const model::TargetArea& target,
                                            const char** why, double wait_phi = 0.0);

  /// One control cycle. Real-time safe.
  const SupervisorOutput& step(const SupervisorInput& in);

  [[nodiscard]] CatchState state() const { return out_.state; }
  /// The last step's output (and what a command since changed in it).
  [[nodiscard]] const SupervisorOutput& output() const { return out_; }
  [[nodiscard]] FaultReason fault() const { return fault_; }
  /// Human-readable reason of the fault ("" if none).
  [[nodiscard]] const char* reason() const { return reason_.data(); }
  [[nodiscard]] StopPhase stop_phase() const { return stop_phase_; }
  [[nodiscard]] bool target_set() const { return target_set_; }
  [[nodiscard]] const model::TargetArea& target() const { return target_; }
  [[nodiscard]] const ThrowTiming& timing() const { return timing_; }
  [[nodiscard]] const CatchParams& params() const { return params_; }
  /// Forces a state (tests and Monte-Carlo episodes that start at ready with drives on).
  void force_state(CatchState s);
  /// The time of the cycle before the next step [s]: commands before the next step are stamped
  /// with it (a run whose first cycle is not at 0 — a motion re-run on a log's clock — so that
  /// an enable before it is not timed from 0); the next step's time replaces it.
  void set_clock(double t) { now_ = t; }
  /// Stay armed (issue 19 item 4, a turn of three darts): a throw that ends normally (hold →
  /// returning) arms the same target again once the board is home, instead of waiting in
  /// ready; an arm while armed, or while returning to be armed again, changes the target. A
  /// disarm, a fault or turning it off ends it.
  /// Real-time safe.
  void set_stay_armed(bool on) { stay_armed_ = on; }
  [[nodiscard]] bool stay_armed() const { return stay_armed_; }

 private:
  void enter(CatchState s, double t);
  void raise(FaultReason f, const char* text, int axis = -1);
  void set_reason(FaultReason f, const char* text, int axis);
  /// kDecelerating from a state with the drives on, else kDrivesOff at once.
  void begin_stop();
  void step_stop(const SupervisorInput& in);

  CatchParams params_;
  SupervisorOutput out_;
  FaultReason fault_ = FaultReason::kNone;
  std::array<char, 160> reason_{};
  model::TargetArea target_;
  bool target_set_ = false;
  double entered_ = 0.0;  ///< time the current state was entered [s]
  double last_dart_seen_ = -1.0;
  Pose last_set_point_ = Pose::Zero();
  bool have_set_point_ = false;
  ThrowTiming timing_;
  StopPhase stop_phase_ = StopPhase::kNone;
  double stop_began_ = 0.0;  ///< [s]
  bool shutdown_ = false;    ///< the stop ends in kDisabled (engine shutdown)
  bool stay_armed_ = false;
  bool rearm_ = false;  ///< returning after a throw that ended normally (not a disarm)
  // Commands latched until the next step().
  bool pending_stop_ = false;
  bool pending_clear_ = false;
  bool pending_tracker_reset_ = false;
  double now_ = 0.0;
};

}  // namespace dartcatch::runtime
