// The catch state machine on its own (issue 6): transitions, refused commands, watchdogs that
// are hard to provoke in the closed loop (overruns, enable timeout).

#include "runtime/catch_supervisor.hpp"

#include <gtest/gtest.h>

#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

const model::TargetArea kT20{model::Ring::kTriple, 20};

struct Harness {
  CatchSupervisor sup{test::shipped_config().runtime};
  SupervisorInput in;
  Harness() {
    in.drives_enabled = true;
    in.last_frame_time = 0.0;
  }
  const SupervisorOutput& cycle(double dt = 125e-6) {
    in.time += dt;
    in.last_frame_time = in.time;  // cameras streaming
    const SupervisorOutput& o = sup.step(in);
    in.frame_processed = false;
    in.tracker_events = 0;
    return o;
  }
  CommandResult::Kind cmd(OperatorCommand c, const model::TargetArea& t = kT20) {
    const char* why = "";
    return sup.command(c, t, &why);
  }
};

TEST(CatchSupervisor, WalksThroughACatch) {
  Harness h;
  EXPECT_EQ(h.sup.state(), CatchState::kDisabled);
  EXPECT_FALSE(h.cycle().drives_on);
  EXPECT_EQ(h.cmd(OperatorCommand::kEnable), CommandResult::Kind::kAccepted);
  EXPECT_TRUE(h.cycle().drives_on);
  EXPECT_EQ(h.sup.state(), CatchState::kReady);  // drives report enabled
  EXPECT_EQ(h.cmd(OperatorCommand::kArm), CommandResult::Kind::kAccepted);
  EXPECT_TRUE(h.cycle().reset_tracker);
  h.in.frame_processed = true;
  h.in.tracker_status = tracking::TrackerStatus::kHandHeld;
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kTracking);
  h.in.frame_processed = true;
  h.in.tracker_events = tracking::kEventThrowDetected;
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kCatching);
  h.in.frame_processed = true;
  h.in.set_point_valid = true;
  h.in.set_point = Pose(0.05, -0.02, 0.1);
  h.in.predicted_impact_time = h.in.time + 0.3;
  EXPECT_EQ(h.cycle().target, Pose(0.05, -0.02, 0.1));
  h.in.set_point_valid = false;
  EXPECT_EQ(h.cycle().target, Pose(0.05, -0.02, 0.1));  // held between frames
  h.in.frame_processed = true;
  h.in.tracker_events = tracking::kEventImpact;
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kHold);
  bool finished = false;
  for (int k = 0; k < 8000 && h.sup.state() == CatchState::kHold; ++k)
    finished |= h.cycle().throw_finished;
  EXPECT_TRUE(finished);
  EXPECT_EQ(h.sup.state(), CatchState::kReturning);
  h.in.setpoint_at_rest = true;
  h.in.pose = test::shipped_config().runtime.home;
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kReady);
}

/// Armed → tracking (a dart in the hand) → catching (the throw detected).
void throw_dart(Harness& h) {
  h.in.frame_processed = true;
  h.in.tracker_status = tracking::TrackerStatus::kHandHeld;
  h.cycle();
  h.in.frame_processed = true;
  h.in.tracker_events = tracking::kEventThrowDetected;
  h.cycle();
}

/// … → hold → returning → home, as WalksThroughACatch; `next`: the target armed while the
/// board returns. Returns whether the cycle at home reset the tracker.
bool throw_and_return(Harness& h, bool disarm_while_returning = false,
                      const model::TargetArea* next = nullptr) {
  throw_dart(h);
  h.in.frame_processed = true;
  h.in.tracker_events = tracking::kEventImpact;
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kHold);
  for (int k = 0; k < 8000 && h.sup.state() == CatchState::kHold; ++k) h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kReturning);
  if (disarm_while_returning) {
    EXPECT_EQ(h.cmd(OperatorCommand::kDisarm), CommandResult::Kind::kAccepted);
  }
  if (next != nullptr) {
    EXPECT_EQ(h.cmd(OperatorCommand::kArm, *next), CommandResult::Kind::kAccepted);
  }
  h.in.setpoint_at_rest = true;
  h.in.pose = test::shipped_config().runtime.home;
  return h.cycle().reset_tracker;
}

TEST(CatchSupervisor, StayArmedArmsTheNextDartOfTheTurnAtHome) {
  Harness h;
  h.sup.set_stay_armed(true);
  (void)h.cmd(OperatorCommand::kEnable);
  h.cycle();
  ASSERT_EQ(h.cmd(OperatorCommand::kArm), CommandResult::Kind::kAccepted);
  h.cycle();
  EXPECT_TRUE(throw_and_return(h));              // a fresh tracker for the next dart, as an arm
  EXPECT_EQ(h.sup.state(), CatchState::kArmed);  // armed again, same target
  EXPECT_EQ(h.sup.target(), kT20);
  // The next dart's target, while armed.
  const model::TargetArea bull{model::Ring::kBull, 0};
  EXPECT_EQ(h.cmd(OperatorCommand::kArm, bull), CommandResult::Kind::kAccepted);
  EXPECT_EQ(h.sup.target(), bull);
  // The next dart's target while the board returns: armed on it at home.
  const model::TargetArea d20{model::Ring::kDouble, 20};
  (void)throw_and_return(h, false, &d20);
  EXPECT_EQ(h.sup.state(), CatchState::kArmed);
  EXPECT_EQ(h.sup.target(), d20);
  // A disarm while the board returns: home in ready, not armed again.
  (void)throw_and_return(h, true);
  EXPECT_EQ(h.sup.state(), CatchState::kReady);
  // Off: ready after the throw, as without it.
  ASSERT_EQ(h.cmd(OperatorCommand::kArm), CommandResult::Kind::kAccepted);
  h.cycle();
  h.sup.set_stay_armed(false);
  (void)throw_and_return(h);
  EXPECT_EQ(h.sup.state(), CatchState::kReady);
  // Without it a disarm in returning is refused, as before.
  ASSERT_EQ(h.cmd(OperatorCommand::kArm), CommandResult::Kind::kAccepted);
  h.cycle();
  throw_dart(h);
  EXPECT_EQ(h.cmd(OperatorCommand::kDisarm), CommandResult::Kind::kAccepted);  // catching
  EXPECT_EQ(h.sup.state(), CatchState::kReturning);
  EXPECT_EQ(h.cmd(OperatorCommand::kDisarm), CommandResult::Kind::kRefused);
}

// A turn's board waits turned for the next dart (SupervisorInput::wait_phi, the control stage's
// turn_wait_phi): the target in ready, armed, tracking, catching before the first set-point and
// returning is home turned by it; the catch's set-point replaces it; disabled stays at home (the
// generator rests where the brakes hold the board anyway). The rotation is taken while disabled,
// returning and armed before the throw (a dart the tracker newly holds), in ready only at an arm
// (the player may be at the board pulling darts), never during the catch.
TEST(CatchSupervisor, BetweenThrowsTheBoardWaitsTurnedByWaitPhi) {
  Harness h;
  const Pose home = test::shipped_config().runtime.home;
  const Pose turned = home + Pose(0.0, 0.0, 1.5);
  h.in.wait_phi = 1.5;
  EXPECT_EQ(h.cycle().target, home);  // disabled
  (void)h.cmd(OperatorCommand::kEnable);
  h.cycle();  // enabling → ready (the drives report enabled)
  ASSERT_EQ(h.sup.state(), CatchState::kReady);
  EXPECT_EQ(h.cycle().target, turned);
  h.in.wait_phi = -1.5;  // the player pulls a dart: the board stays
  EXPECT_EQ(h.cycle().target, turned);
  const char* why = "";
  ASSERT_EQ(h.sup.command(OperatorCommand::kArm, kT20, &why, -1.5), CommandResult::Kind::kAccepted);
  EXPECT_EQ(h.cycle().target, home + Pose(0.0, 0.0, -1.5));  // armed: the arm's rotation
  ASSERT_EQ(h.cmd(OperatorCommand::kDisarm), CommandResult::Kind::kAccepted);
  h.in.wait_phi = 0.0;  // (the control stage arms with the rotation it then keeps asking for)
  ASSERT_EQ(h.sup.command(OperatorCommand::kArm, kT20, &why, 0.0), CommandResult::Kind::kAccepted);
  EXPECT_EQ(h.cycle().target, home);  // armed at the arm's rotation …
  h.in.wait_phi = 1.5;
  EXPECT_EQ(h.cycle().target, turned);  // … and a dart newly held in the board turns it
  h.in.frame_processed = true;
  h.in.tracker_status = tracking::TrackerStatus::kHandHeld;
  EXPECT_EQ(h.cycle().target, turned);  // tracking
  h.in.frame_processed = true;
  h.in.tracker_events = tracking::kEventThrowDetected;
  EXPECT_EQ(h.cycle().target, turned);  // catching, no set-point yet
  h.in.wait_phi = -1.5;                 // during the catch: kept
  EXPECT_EQ(h.cycle().target, turned);
  ASSERT_EQ(h.sup.state(), CatchState::kCatching);
  h.in.frame_processed = true;
  h.in.set_point_valid = true;
  h.in.set_point = Pose(0.05, -0.02, 1.4);
  h.in.predicted_impact_time = h.in.time + 0.3;
  EXPECT_EQ(h.cycle().target, Pose(0.05, -0.02, 1.4));
  h.in.frame_processed = true;
  h.in.tracker_events = tracking::kEventImpact;
  h.cycle();
  for (int k = 0; k < 8000 && h.sup.state() == CatchState::kHold; ++k) h.cycle();
  ASSERT_EQ(h.sup.state(), CatchState::kReturning);
  h.in.wait_phi = -1.5;  // the dart stuck: the next one's rotation
  EXPECT_EQ(h.cycle().target, home + Pose(0.0, 0.0, -1.5));
}

TEST(CatchSupervisor, ConsecutiveOverrunsRaiseAFault) {
  Harness h;
  (void)h.cmd(OperatorCommand::kEnable);
  h.cycle();
  h.in.consecutive_overruns = test::shipped_config().runtime.watchdog.max_consecutive_overruns - 1;
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kReady);
  ++h.in.consecutive_overruns;
  const SupervisorOutput& o = h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kFault);
  EXPECT_EQ(h.sup.fault(), FaultReason::kOverruns);
  EXPECT_TRUE(o.request_stop);
  EXPECT_TRUE(o.drives_on);  // a controlled stop needs the drives
}

TEST(CatchSupervisor, DrivesThatDoNotEnableRaiseAFault) {
  Harness h;
  h.in.drives_enabled = false;
  (void)h.cmd(OperatorCommand::kEnable);
  const double timeout = test::shipped_config().runtime.watchdog.enable_timeout;
  while (h.sup.state() == CatchState::kEnabling && h.in.time < 2.0 * timeout) h.cycle();
  EXPECT_EQ(h.sup.fault(), FaultReason::kEnableTimeout);
  EXPECT_NEAR(h.in.time, timeout, 1e-3);
}

// A run whose cycles start at t = 100 s (a motion re-run on a log's clock): the enable is timed
// from the clock it was given, not from 0 (which had faulted it in the first cycle).
TEST(CatchSupervisor, AnEnableIsTimedFromTheClockItWasGiven) {
  Harness h;
  h.in.drives_enabled = false;
  h.in.time = 100.0;
  h.sup.set_clock(h.in.time);
  (void)h.cmd(OperatorCommand::kEnable);
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kEnabling) << "not timed out against 0";
  const double timeout = test::shipped_config().runtime.watchdog.enable_timeout;
  while (h.sup.state() == CatchState::kEnabling && h.in.time < 100.0 + 2.0 * timeout) h.cycle();
  EXPECT_EQ(h.sup.fault(), FaultReason::kEnableTimeout);
  EXPECT_NEAR(h.in.time, 100.0 + timeout, 1e-3);
}

TEST(CatchSupervisor, TheFirstFaultReasonIsKept) {
  Harness h;
  (void)h.cmd(OperatorCommand::kEnable);
  h.cycle();
  (void)h.cmd(OperatorCommand::kEmergencyStop);
  h.in.drive_fault = true;
  h.in.drive_fault_axis = 2;
  h.cycle();
  EXPECT_EQ(h.sup.fault(), FaultReason::kEmergencyStop);
  EXPECT_STREQ(h.sup.reason(), "emergency stop by the operator");
  // Reset waits for the controller to have stopped and the drive fault to be gone.
  EXPECT_EQ(h.cmd(OperatorCommand::kResetFault), CommandResult::Kind::kQueued);
  h.in.control_mode = control::ControlMode::kStopped;
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kFault);
  h.in.drive_fault = false;
  EXPECT_TRUE(h.cycle().clear_controller_fault);
  // Disabled, not ready: a reset acknowledges the stop, the operator enables again.
  EXPECT_EQ(h.sup.state(), CatchState::kDisabled);
  EXPECT_EQ(h.sup.fault(), FaultReason::kNone);
}

TEST(CatchSupervisor, RefusedCommandsSayWhy) {
  Harness h;
  const char* why = "";
  EXPECT_EQ(h.sup.command(OperatorCommand::kDisarm, kT20, &why), CommandResult::Kind::kRefused);
  EXPECT_STRNE(why, "");
  EXPECT_EQ(h.sup.command(OperatorCommand::kArm, kT20, &why), CommandResult::Kind::kRefused);
  EXPECT_NE(std::string(why).find("ready"), std::string::npos);
  // Emergency stop always works, even from disabled.
  EXPECT_EQ(h.sup.command(OperatorCommand::kEmergencyStop, kT20, &why),
            CommandResult::Kind::kAccepted);
  EXPECT_EQ(h.sup.state(), CatchState::kFault);
}

/// A harness in ready: enabled, drives on.
Harness ready() {
  Harness h;
  (void)h.cmd(OperatorCommand::kEnable);
  h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kReady);
  return h;
}

TEST(CatchSupervisor, AnEmergencyStopFromDisabledNeverEnablesTheDrives) {
  Harness h;
  h.in.drives_enabled = false;
  EXPECT_FALSE(h.cycle().drives_on);
  EXPECT_EQ(h.cmd(OperatorCommand::kEmergencyStop), CommandResult::Kind::kAccepted);
  for (int k = 0; k < 8000; ++k) {  // 1 s
    const SupervisorOutput& o = h.cycle();
    ASSERT_FALSE(o.drives_on) << "cycle " << k;
    ASSERT_FALSE(o.request_stop) << "cycle " << k;  // nothing moves: no stop ramp either
    ASSERT_EQ(o.stop_phase, StopPhase::kDrivesOff);
  }
  EXPECT_EQ(h.sup.state(), CatchState::kFault);
  EXPECT_EQ(h.sup.fault(), FaultReason::kEmergencyStop);
  EXPECT_EQ(h.cmd(OperatorCommand::kResetFault), CommandResult::Kind::kQueued);
  EXPECT_FALSE(h.cycle().drives_on);
  EXPECT_EQ(h.sup.state(), CatchState::kDisabled);
  EXPECT_FALSE(h.cycle().drives_on);
}

TEST(CatchSupervisor, AnEmergencyStopFromEnablingTurnsTheDrivesOffAtOnce) {
  Harness h;
  h.in.drives_enabled = false;
  (void)h.cmd(OperatorCommand::kEnable);
  EXPECT_TRUE(h.cycle().drives_on);  // the enable sequence runs
  (void)h.cmd(OperatorCommand::kEmergencyStop);
  EXPECT_FALSE(h.cycle().drives_on);
  EXPECT_EQ(h.sup.stop_phase(), StopPhase::kDrivesOff);
}

TEST(CatchSupervisor, AStopDeceleratesWithTheDrivesOnThenDisablesThemAtRest) {
  Harness h = ready();
  (void)h.cmd(OperatorCommand::kArm);
  h.cycle();
  (void)h.cmd(OperatorCommand::kEmergencyStop);
  const SupervisorOutput& first = h.cycle();
  EXPECT_TRUE(first.request_stop);
  EXPECT_TRUE(first.drives_on);
  EXPECT_EQ(first.stop_phase, StopPhase::kDecelerating);
  // The controller's ramp is running, the board moves: drives stay on.
  h.in.control_mode = control::ControlMode::kStopping;
  h.in.velocity = Pose(0.5, 0.0, 0.0);
  for (int k = 0; k < 800; ++k) ASSERT_TRUE(h.cycle().drives_on);
  // Ramp done, but the board still swings faster than rest_speed: still on.
  h.in.control_mode = control::ControlMode::kStopped;
  h.in.velocity = Pose(0.01, 0.0, 0.0);
  EXPECT_TRUE(h.cycle().drives_on);
  h.in.velocity = Pose(0.0, 0.0, 0.2);  // … or turns faster than rest_angular_speed
  EXPECT_TRUE(h.cycle().drives_on);
  h.in.velocity = Pose(0.001, 0.0, 0.01);  // at rest
  const SupervisorOutput& off = h.cycle();
  EXPECT_FALSE(off.drives_on);
  EXPECT_EQ(off.stop_phase, StopPhase::kDrivesOff);
  EXPECT_EQ(h.sup.state(), CatchState::kFault);
  EXPECT_FALSE(h.cycle().drives_on);  // and stays off
}

TEST(CatchSupervisor, TheStopDisablesTheDrivesAfterMaxTimeAtTheLatest) {
  Harness h = ready();
  const double max_time = test::shipped_config().runtime.stop.max_time;
  (void)h.cmd(OperatorCommand::kEmergencyStop);
  const double t0 = h.in.time;
  h.in.control_mode = control::ControlMode::kStopping;  // never completes
  h.in.velocity = Pose(0.3, 0.0, 0.0);
  while (h.cycle().drives_on && h.in.time < t0 + 5.0) {
  }
  EXPECT_NEAR(h.in.time - t0, max_time, 2 * 125e-6);
}

TEST(CatchSupervisor, ALostDriveBusTurnsTheDrivesOffAtOnce) {
  Harness h = ready();
  h.in.cycles_without_drive_data = test::shipped_config().runtime.watchdog.drive_timeout_cycles;
  const SupervisorOutput& o = h.cycle();
  EXPECT_EQ(h.sup.fault(), FaultReason::kDriveCommLost);
  EXPECT_FALSE(o.drives_on);  // nothing commanded arrives; when it does again: disabled
  EXPECT_EQ(o.stop_phase, StopPhase::kDrivesOff);
}

TEST(CatchSupervisor, DisableIsRefusedDuringTheControlledStop) {
  Harness h = ready();
  (void)h.cmd(OperatorCommand::kEmergencyStop);
  h.in.control_mode = control::ControlMode::kStopping;
  h.in.velocity = Pose(0.3, 0.0, 0.0);
  h.cycle();
  const char* why = "";
  EXPECT_EQ(h.sup.command(OperatorCommand::kDisable, kT20, &why), CommandResult::Kind::kRefused);
  EXPECT_NE(std::string(why).find("stop"), std::string::npos) << why;
  h.in.control_mode = control::ControlMode::kStopped;
  h.in.velocity = Pose::Zero();
  h.cycle();
  EXPECT_EQ(h.cmd(OperatorCommand::kDisable), CommandResult::Kind::kAccepted);
  EXPECT_EQ(h.sup.state(), CatchState::kDisabled);
}

TEST(CatchSupervisor, AMissingOperatorHeartbeatStopsAnArmedRobotOnly) {
  Harness h = ready();
  h.in.operator_silent = true;
  for (int k = 0; k < 100; ++k) h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kReady);  // at rest at home: nothing to stop
  (void)h.cmd(OperatorCommand::kArm);
  const SupervisorOutput& o = h.cycle();
  EXPECT_EQ(h.sup.state(), CatchState::kFault);
  EXPECT_EQ(h.sup.fault(), FaultReason::kOperatorHeartbeat);
  EXPECT_TRUE(o.request_stop);
  EXPECT_STREQ(to_string(FaultReason::kOperatorHeartbeat), "operator heartbeat lost");
}

TEST(CatchSupervisor, ShutdownStopsAndEndsDisabledWithoutAFault) {
  Harness h = ready();
  (void)h.cmd(OperatorCommand::kArm);
  h.cycle();
  EXPECT_EQ(h.cmd(OperatorCommand::kShutdown), CommandResult::Kind::kAccepted);
  const SupervisorOutput& o = h.cycle();
  EXPECT_TRUE(o.request_stop);
  EXPECT_TRUE(o.drives_on);
  EXPECT_EQ(h.sup.fault(), FaultReason::kShutdown);
  h.in.control_mode = control::ControlMode::kStopped;
  h.in.velocity = Pose::Zero();
  EXPECT_FALSE(h.cycle().drives_on);
  EXPECT_EQ(h.sup.state(), CatchState::kDisabled);
  EXPECT_EQ(h.sup.fault(), FaultReason::kNone);
  // From disabled a shutdown changes nothing.
  EXPECT_EQ(h.cmd(OperatorCommand::kShutdown), CommandResult::Kind::kAccepted);
  EXPECT_FALSE(h.cycle().drives_on);
  EXPECT_EQ(h.sup.state(), CatchState::kDisabled);
}

TEST(CatchSupervisor, AnEmergencyStopDuringAShutdownStaysAFault) {
  Harness h = ready();
  (void)h.cmd(OperatorCommand::kShutdown);
  h.cycle();
  (void)h.cmd(OperatorCommand::kEmergencyStop);
  h.in.control_mode = control::ControlMode::kStopped;
  h.in.velocity = Pose::Zero();
  EXPECT_FALSE(h.cycle().drives_on);
  EXPECT_EQ(h.sup.state(), CatchState::kFault);  // the operator acknowledges it
  EXPECT_EQ(h.sup.fault(), FaultReason::kEmergencyStop);
}

}  // namespace
}  // namespace dartcatch::runtime
