// CiA 402 device state machine of the simulated drive (issue 5, "Drives"): the full transition
// table driven by the controlword, the statusword patterns, power-up, fault reaction and fault
// reset on the rising edge of bit 7, the mode of operation, the communication watchdog and
// fault injection.

#include <gtest/gtest.h>

#include <vector>

#include "cia402_test_util.hpp"

namespace dartcatch::sim {
namespace {

using cia402::State;
using test_util::boot;
using test_util::cycle;
using test_util::drive_to;
using test_util::shipped_drive;

struct Transition {
  State from;
  std::uint16_t controlword;
  State to;
  const char* name;  ///< CiA 402 transition number or "stay"
};

TEST(Cia402StateMachine, TransitionTable) {
  const std::vector<Transition> table = {
      {State::kSwitchOnDisabled, cia402::kShutdown, State::kReadyToSwitchOn, "2"},
      {State::kSwitchOnDisabled, cia402::kSwitchOn, State::kSwitchOnDisabled, "stay"},
      {State::kSwitchOnDisabled, cia402::kEnableOperation, State::kSwitchOnDisabled, "stay"},
      {State::kSwitchOnDisabled, cia402::kDisableVoltage, State::kSwitchOnDisabled, "stay"},
      {State::kSwitchOnDisabled, cia402::kQuickStop, State::kSwitchOnDisabled, "stay"},
      {State::kReadyToSwitchOn, cia402::kSwitchOn, State::kSwitchedOn, "3"},
      {State::kReadyToSwitchOn, cia402::kEnableOperation, State::kSwitchedOn, "3 (4 next)"},
      {State::kReadyToSwitchOn, cia402::kDisableVoltage, State::kSwitchOnDisabled, "7"},
      {State::kReadyToSwitchOn, cia402::kQuickStop, State::kSwitchOnDisabled, "7"},
      {State::kReadyToSwitchOn, cia402::kShutdown, State::kReadyToSwitchOn, "stay"},
      {State::kSwitchedOn, cia402::kEnableOperation, State::kOperationEnabled, "4"},
      {State::kSwitchedOn, cia402::kShutdown, State::kReadyToSwitchOn, "6"},
      {State::kSwitchedOn, cia402::kDisableVoltage, State::kSwitchOnDisabled, "10"},
      {State::kSwitchedOn, cia402::kQuickStop, State::kSwitchOnDisabled, "10"},
      {State::kSwitchedOn, cia402::kSwitchOn, State::kSwitchedOn, "stay"},
      {State::kOperationEnabled, cia402::kDisableOperation, State::kSwitchedOn, "5"},
      {State::kOperationEnabled, cia402::kShutdown, State::kReadyToSwitchOn, "8"},
      {State::kOperationEnabled, cia402::kDisableVoltage, State::kSwitchOnDisabled, "9"},
      {State::kOperationEnabled, cia402::kQuickStop, State::kQuickStopActive, "11"},
      {State::kOperationEnabled, cia402::kEnableOperation, State::kOperationEnabled, "stay"},
      {State::kQuickStopActive, cia402::kDisableVoltage, State::kSwitchOnDisabled, "12"},
      {State::kQuickStopActive, cia402::kEnableOperation, State::kOperationEnabled, "16"},
      {State::kQuickStopActive, cia402::kQuickStop, State::kQuickStopActive, "stay"},
      {State::kQuickStopActive, cia402::kShutdown, State::kQuickStopActive, "stay"},
      {State::kFault, cia402::kEnableOperation, State::kFault, "stay"},
      {State::kFault, cia402::kShutdown, State::kFault, "stay"},
      {State::kFault, cia402::kFaultReset, State::kSwitchOnDisabled, "15"},
      {State::kFaultReactionActive, cia402::kFaultReset, State::kFaultReactionActive, "stay"},
      {State::kNotReadyToSwitchOn, cia402::kShutdown, State::kNotReadyToSwitchOn, "stay"},
  };
  // Bits that are not part of a command (e.g. manufacturer bits 11–15, halt bit 8) must not
  // change the decoding.
  for (const std::uint16_t extra : {std::uint16_t{0}, std::uint16_t{0x0100 | 0x0800}}) {
    for (const Transition& t : table) {
      Cia402Drive d(shipped_drive());
      drive_to(d, t.from);
      d.command(
          {static_cast<std::uint16_t>(t.controlword | extra), cia402::kModeCyclicSyncTorque, 0.0},
          true);
      EXPECT_EQ(d.state(), t.to) << cia402::to_string(t.from) << " + controlword 0x" << std::hex
                                 << (t.controlword | extra) << " (transition " << t.name
                                 << ") gave " << cia402::to_string(d.state());
      EXPECT_EQ(cia402::state_of(d.feedback().statusword), d.state());
    }
  }
}

TEST(Cia402StateMachine, StatuswordPatterns) {
  // CiA 402 Table "Statusword state coding": mask 0x4F or 0x6F, pattern.
  struct Pattern {
    State state;
    std::uint16_t mask, value;
  };
  const Pattern patterns[] = {
      {State::kNotReadyToSwitchOn, 0x4F, 0x00},  {State::kSwitchOnDisabled, 0x4F, 0x40},
      {State::kReadyToSwitchOn, 0x6F, 0x21},     {State::kSwitchedOn, 0x6F, 0x23},
      {State::kOperationEnabled, 0x6F, 0x27},    {State::kQuickStopActive, 0x6F, 0x07},
      {State::kFaultReactionActive, 0x4F, 0x0F}, {State::kFault, 0x4F, 0x08},
  };
  for (const Pattern& p : patterns) {
    Cia402Drive d(shipped_drive());
    drive_to(d, p.state);
    const std::uint16_t sw = d.feedback().statusword;
    EXPECT_EQ(sw & p.mask, p.value) << cia402::to_string(p.state) << ": 0x" << std::hex << sw;
    EXPECT_NE(sw & cia402::kSwRemote, 0);
    EXPECT_EQ(cia402::state_of(sw), p.state);
  }
}

TEST(Cia402StateMachine, PowerUpLastsTheBootTime) {
  const DriveParams p = shipped_drive();
  Cia402Drive d(p);
  d.reset(0.0);
  const int ticks = test_util::ticks_per_cycle(p);
  int cycles = 0;
  while (d.state() == State::kNotReadyToSwitchOn && cycles < 100000) {
    cycle(d, cia402::kShutdown);  // ignored while booting
    ++cycles;
  }
  EXPECT_EQ(d.state(), State::kSwitchOnDisabled);
  const double t = cycles * ticks / p.torque_loop_rate;
  EXPECT_NEAR(t, p.boot_time, 1.0 / p.torque_loop_rate * ticks);
}

TEST(Cia402StateMachine, FaultReactionThenFaultThenResetOnTheRisingEdge) {
  const DriveParams p = shipped_drive();
  ASSERT_GT(p.fault_reaction_time, 0.0);
  Cia402Drive d(p);
  drive_to(d, State::kOperationEnabled);
  cycle(d, cia402::kEnableOperation, 2.0);
  ASSERT_GT(d.torque(), 1.0);
  d.inject(Fault::kOverTorque);
  EXPECT_EQ(d.state(), State::kFaultReactionActive);
  EXPECT_EQ(d.torque(), 0.0);
  EXPECT_EQ(d.feedback().error_code, 0x8311);
  int ticks = 0;
  while (d.state() == State::kFaultReactionActive && ticks < 1000000) {
    EXPECT_EQ(d.tick(), 0.0);
    ++ticks;
  }
  EXPECT_EQ(d.state(), State::kFault);
  EXPECT_NEAR(ticks / p.torque_loop_rate, p.fault_reaction_time, 1.0 / p.torque_loop_rate);

  // Bit 7 held high before: no edge, no reset. Low, then high: reset (transition 15).
  cycle(d, cia402::kFaultReset);  // edge → reset
  EXPECT_EQ(d.state(), State::kSwitchOnDisabled);
  EXPECT_EQ(d.fault(), Fault::kNone);
  EXPECT_EQ(d.feedback().error_code, 0);
  d.inject(Fault::kOverSpeed);
  for (int i = 0; i < 100; ++i) cycle(d, cia402::kFaultReset);  // still high: no new edge
  EXPECT_EQ(d.state(), State::kFault);
  cycle(d, 0);
  cycle(d, cia402::kFaultReset);
  EXPECT_EQ(d.state(), State::kSwitchOnDisabled);
}

TEST(Cia402StateMachine, OnlyCyclicSynchronousTorqueIsAccepted) {
  Cia402Drive d(shipped_drive());
  d.reset(0.0);
  for (int i = 0; i < 100000 && d.state() == State::kNotReadyToSwitchOn; ++i) {
    cycle(d, cia402::kDisableVoltage, 0.0, cia402::kModeNone);
  }
  ASSERT_EQ(d.mode_display(), cia402::kModeNone);
  // Cyclic synchronous position (8): refused, mode display stays "no mode", warning bit.
  cycle(d, cia402::kShutdown, 0.0, 8);
  cycle(d, cia402::kSwitchOn, 0.0, 8);
  cycle(d, cia402::kEnableOperation, 3.0, 8);
  cycle(d, cia402::kEnableOperation, 3.0, 8);
  EXPECT_EQ(d.state(), State::kOperationEnabled);  // the state machine itself still runs
  EXPECT_EQ(d.mode_display(), cia402::kModeNone);
  EXPECT_EQ(d.refused_modes(), 1);
  EXPECT_NE(d.feedback().statusword & cia402::kSwWarning, 0);
  EXPECT_EQ(d.torque(), 0.0) << "a target torque without CST must not be applied";
  cycle(d, cia402::kEnableOperation, 3.0, 9);  // CSV: a new refused request
  EXPECT_EQ(d.refused_modes(), 2);
  cycle(d, cia402::kEnableOperation, 3.0, cia402::kModeCyclicSyncTorque);
  EXPECT_EQ(d.mode_display(), cia402::kModeCyclicSyncTorque);
  EXPECT_EQ(d.feedback().statusword & cia402::kSwWarning, 0);
  EXPECT_GT(d.torque(), 1.0);
  // CST active, then a refused request: the active mode stays CST.
  cycle(d, cia402::kEnableOperation, 3.0, 1);
  EXPECT_EQ(d.mode_display(), cia402::kModeCyclicSyncTorque);
  EXPECT_EQ(d.refused_modes(), 3);
}

TEST(Cia402StateMachine, TorqueOnlyInOperationEnabled) {
  for (const State s : {State::kSwitchOnDisabled, State::kReadyToSwitchOn, State::kSwitchedOn}) {
    Cia402Drive d(shipped_drive());
    drive_to(d, s);
    const std::uint16_t hold = s == State::kSwitchOnDisabled  ? cia402::kDisableVoltage
                               : s == State::kReadyToSwitchOn ? cia402::kShutdown
                                                              : cia402::kSwitchOn;
    for (int i = 0; i < 20; ++i) cycle(d, hold, 4.0);
    EXPECT_EQ(d.state(), s);
    EXPECT_EQ(d.torque(), 0.0) << cia402::to_string(s);
  }
}

TEST(Cia402StateMachine, QuickStopRampsTheTorqueToZero) {
  const DriveParams p = shipped_drive();
  Cia402Drive d(p);
  drive_to(d, State::kOperationEnabled);
  const double T0 = 4.0;
  for (int i = 0; i < 100; ++i) cycle(d, cia402::kEnableOperation, T0);
  ASSERT_NEAR(d.torque(), T0, 1e-6);
  d.command({cia402::kQuickStop, cia402::kModeCyclicSyncTorque, T0}, true);
  ASSERT_EQ(d.state(), State::kQuickStopActive);
  EXPECT_EQ(d.feedback().statusword & cia402::kSwQuickStop, 0);
  int ticks = 0;
  double previous = d.torque();
  while (std::abs(d.torque()) > 1e-9 && ticks < 10000000) {
    const double T = d.tick();
    EXPECT_LE(T, previous + 1e-12) << "not monotonic at tick " << ticks;
    previous = T;
    ++ticks;
  }
  // The demand reaches zero after T0 / ramp; the lag adds a few time constants.
  const double t = ticks / p.torque_loop_rate;
  EXPECT_GT(t, T0 / p.quick_stop_ramp - 1e-9);
  EXPECT_LT(t, T0 / p.quick_stop_ramp + 40.0 * p.time_constant);
  EXPECT_EQ(d.state(), State::kQuickStopActive);  // stays there until told otherwise
}

TEST(Cia402StateMachine, WatchdogFaultsAfterTheConfiguredCycles) {
  const DriveParams p = shipped_drive();
  Cia402Drive d(p);
  drive_to(d, State::kOperationEnabled);
  for (long i = 1; i < p.watchdog_cycles; ++i) {
    cycle(d, cia402::kEnableOperation, 1.0, cia402::kModeCyclicSyncTorque, false);
    ASSERT_EQ(d.state(), State::kOperationEnabled) << "after " << i << " missed cycles";
  }
  cycle(d, cia402::kEnableOperation, 1.0, cia402::kModeCyclicSyncTorque, true);  // rearms
  for (long i = 1; i < p.watchdog_cycles; ++i) {
    cycle(d, cia402::kEnableOperation, 1.0, cia402::kModeCyclicSyncTorque, false);
  }
  ASSERT_EQ(d.state(), State::kOperationEnabled);
  cycle(d, cia402::kEnableOperation, 1.0, cia402::kModeCyclicSyncTorque, false);
  EXPECT_NE(d.state(), State::kOperationEnabled);
  EXPECT_EQ(d.fault(), Fault::kCommunication);
  EXPECT_EQ(d.feedback().error_code, 0x8130);
  EXPECT_EQ(d.torque(), 0.0);

  // No watchdog while switch-on disabled (nothing to protect).
  Cia402Drive idle(p);
  boot(idle);
  for (long i = 0; i < 3 * p.watchdog_cycles; ++i) {
    cycle(idle, cia402::kDisableVoltage, 0.0, cia402::kModeCyclicSyncTorque, false);
  }
  EXPECT_EQ(idle.state(), State::kSwitchOnDisabled);
}

TEST(Cia402StateMachine, InjectedFaultsReportTheirErrorCodes) {
  for (const Fault f : {Fault::kOverTorque, Fault::kOverSpeed, Fault::kCommunication}) {
    Cia402Drive d(shipped_drive());
    drive_to(d, State::kOperationEnabled);
    d.inject(f);
    for (int i = 0; i < 1000 && d.state() != State::kFault; ++i) cycle(d, cia402::kEnableOperation);
    EXPECT_EQ(d.state(), State::kFault) << to_string(f);
    EXPECT_EQ(d.fault(), f);
    EXPECT_EQ(d.feedback().error_code, error_code(f));
    EXPECT_NE(d.feedback().statusword & cia402::kSwFault, 0);
  }
}

TEST(Cia402FaultCommand, ParsesTheDocumentedSyntax) {
  FaultCommand c = parse_fault_command("axis 3 overtorque");
  EXPECT_EQ(c.axis, 2);
  EXPECT_EQ(c.fault, Fault::kOverTorque);
  c = parse_fault_command("  axis\t6   overspeed ");
  EXPECT_EQ(c.axis, 5);
  EXPECT_EQ(c.fault, Fault::kOverSpeed);
  EXPECT_EQ(parse_fault_command("axis 1 watchdog").fault, Fault::kCommunication);
  EXPECT_EQ(parse_fault_command("axis 1 communication").fault, Fault::kCommunication);
}

TEST(Cia402FaultCommand, RefusesMalformedCommandsNamingTheProblem) {
  const struct {
    const char* text;
    const char* expected;
  } bad[] = {
      {"", "has 0 words"},
      {"axis 3", "has 2 words"},
      {"axle 3 overtorque", "'axle' is not 'axis'"},
      {"axis 0 overtorque", "axis '0'"},
      {"axis 7 overtorque", "axis '7'"},
      {"axis -1 overtorque", "axis '-1'"},
      {"axis 3x overtorque", "axis '3x'"},
      {"axis 3 overheat", "unknown fault 'overheat'"},
      {"axis 3 overtorque now", "has 4 words"},
  };
  for (const auto& b : bad) {
    try {
      (void)parse_fault_command(b.text);
      ADD_FAILURE() << "accepted '" << b.text << "'";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(b.expected), std::string::npos) << "'" << b.text << "': " << msg;
      EXPECT_NE(msg.find("axis N FAULT"), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace dartcatch::sim
