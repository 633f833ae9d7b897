#pragma once
// Helpers of the CiA 402 drive tests: one control cycle of a single drive, power-up, driving
// the state machine to a given state.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/cia402_drive.hpp"
#include "support/test_config.hpp"

namespace dartcatch::sim::test_util {

using cia402::State;

inline DriveParams shipped_drive() { return dartcatch::test::shipped_config().drives; }

inline int ticks_per_cycle(const DriveParams& p) {
  return static_cast<int>(
      std::lround(p.torque_loop_rate * dartcatch::test::shipped_config().controller.sample_time));
}

/// One control cycle: the command, then the torque-loop ticks with the motor at `angle`.
inline void cycle(Cia402Drive& d, std::uint16_t cw, double torque = 0.0,
                  std::int8_t mode = cia402::kModeCyclicSyncTorque, bool fresh = true,
                  double angle = 0.0) {
  d.command({cw, mode, torque}, fresh);
  const int n = ticks_per_cycle(d.params());
  for (int i = 0; i < n; ++i) {
    (void)d.tick();
    d.sample(angle);
  }
}

/// Power-up and wait until "switch on disabled".
inline void boot(Cia402Drive& d) {
  d.reset(0.0);
  for (int i = 0; i < 1000000 && d.state() == State::kNotReadyToSwitchOn; ++i) {
    cycle(d, cia402::kDisableVoltage);
  }
  ASSERT_EQ(d.state(), State::kSwitchOnDisabled);
}

/// From power-up to `target` through the standard transitions.
inline void drive_to(Cia402Drive& d, State target) {
  boot(d);
  switch (target) {
    case State::kNotReadyToSwitchOn:
      d.reset(0.0);
      return;
    case State::kSwitchOnDisabled:
      return;
    case State::kReadyToSwitchOn:
      cycle(d, cia402::kShutdown);
      break;
    case State::kSwitchedOn:
      cycle(d, cia402::kShutdown);
      cycle(d, cia402::kSwitchOn);
      break;
    case State::kOperationEnabled:
      cycle(d, cia402::kShutdown);
      cycle(d, cia402::kSwitchOn);
      cycle(d, cia402::kEnableOperation);
      break;
    case State::kQuickStopActive:
      cycle(d, cia402::kShutdown);
      cycle(d, cia402::kSwitchOn);
      cycle(d, cia402::kEnableOperation);
      cycle(d, cia402::kQuickStop);
      break;
    case State::kFaultReactionActive:
      d.inject(Fault::kOverSpeed);
      break;
    case State::kFault:
      d.inject(Fault::kOverSpeed);
      for (int i = 0; i < 100000 && d.state() != State::kFault; ++i) cycle(d, 0);
      break;
  }
  ASSERT_EQ(d.state(), target) << "could not reach " << cia402::to_string(target);
}

}  // namespace dartcatch::sim::test_util
