#include "runtime/drive_master.hpp"

namespace dartcatch::runtime {

void DriveMaster::command(bool enable, const CableVector& torque, cia402::RxArray& rx) {
  using cia402::State;
  const bool reset_low = reset_phase_ == 2;
  const bool reset_edge = reset_phase_ == 1;
  if (reset_phase_ > 0) --reset_phase_;
  for (int i = 0; i < cia402::kAxes; ++i) {
    cia402::RxPdo& p = rx[static_cast<std::size_t>(i)];
    p.mode = cia402::kModeCyclicSyncTorque;
    p.target_torque = torque[i];
    const State s = state_[static_cast<std::size_t>(i)];
    if (s == State::kFault || s == State::kFaultReactionActive) {
      p.controlword = reset_edge ? cia402::kFaultReset : (reset_low ? 0 : cia402::kDisableVoltage);
      continue;
    }
    if (!enable) {
      p.controlword = cia402::kDisableVoltage;
      continue;
    }
    switch (s) {
      case State::kSwitchOnDisabled:
        p.controlword = cia402::kShutdown;
        break;
      case State::kReadyToSwitchOn:
        p.controlword = cia402::kSwitchOn;
        break;
      case State::kSwitchedOn:
      case State::kOperationEnabled:
        p.controlword = cia402::kEnableOperation;
        break;
      case State::kQuickStopActive:
        p.controlword = cia402::kDisableVoltage;
        break;
      default:
        p.controlword = cia402::kDisableVoltage;
        break;  // not ready yet: wait
    }
  }
}

void DriveMaster::feedback(const cia402::TxArray& tx) {
  enabled_ = 0;
  fault_axis_ = -1;
  for (int i = 0; i < cia402::kAxes; ++i) {
    const cia402::TxPdo& p = tx[static_cast<std::size_t>(i)];
    const cia402::State s = cia402::state_of(p.statusword);
    state_[static_cast<std::size_t>(i)] = s;
    statusword_[static_cast<std::size_t>(i)] = p.statusword;
    if (s == cia402::State::kOperationEnabled) ++enabled_;
    if ((s == cia402::State::kFault || s == cia402::State::kFaultReactionActive) &&
        fault_axis_ < 0) {
      fault_axis_ = i;
    }
    angle_[i] = cia402::counts_to_rad(p.position, counts_);
    velocity_[i] = p.velocity;
  }
}

}  // namespace dartcatch::runtime
