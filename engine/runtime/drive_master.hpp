#pragma once
// The master's side of six CiA 402 drives in cyclic synchronous torque mode (docs/drive-bus.md):
// walks each axis through the enable sequence (switch on disabled → ready to switch on →
// switched on → operation enabled) while `enable` is set, disables voltage otherwise, pulses the
// fault-reset bit on request, and decodes the feedback into motor angles and velocities for the
// controller. Whatever carries the process data (io::DriveBus, the in-process simulator) is
// the caller's business. Real-time safe (no allocation, no exceptions).

#include "common/cia402.hpp"
#include "common/types.hpp"

namespace dartcatch::runtime {

class DriveMaster {
 public:
  /// `encoder_counts` per motor revolution (drives.yaml).
  explicit DriveMaster(long encoder_counts) : counts_(encoder_counts) {}

  /// Requests a fault reset: one cycle with bit 7 low, then its rising edge.
  void request_fault_reset() { reset_phase_ = 2; }

  /// The RxPDOs of this cycle. `torque` [N·m] is sent as the target in every state (a drive
  /// applies it only in "operation enabled").
  void command(bool enable, const CableVector& torque, cia402::RxArray& rx);

  /// Decodes the feedback of the last cycle.
  void feedback(const cia402::TxArray& tx);

  [[nodiscard]] bool all_enabled() const { return enabled_ == cia402::kAxes; }
  [[nodiscard]] bool any_fault() const { return fault_axis_ >= 0; }
  [[nodiscard]] int first_fault_axis() const { return fault_axis_; }
  [[nodiscard]] const CableVector& motor_angle() const { return angle_; }
  [[nodiscard]] const CableVector& motor_velocity() const { return velocity_; }
  [[nodiscard]] cia402::State state(int axis) const {
    return state_[static_cast<std::size_t>(axis)];
  }
  [[nodiscard]] std::uint16_t statusword(int axis) const {
    return statusword_[static_cast<std::size_t>(axis)];
  }

 private:
  long counts_;
  int reset_phase_ = 0;
  int enabled_ = 0;
  int fault_axis_ = -1;
  std::array<cia402::State, cia402::kAxes> state_{};
  std::array<std::uint16_t, cia402::kAxes> statusword_{};
  CableVector angle_ = CableVector::Zero();
  CableVector velocity_ = CableVector::Zero();
};

}  // namespace dartcatch::runtime
