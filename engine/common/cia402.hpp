#pragma once
// CiA 402 (IEC 61800-7-201) process data of one servo axis in cyclic synchronous torque mode,
// shared by the simulated drives (sim::Cia402Drive) and every drive bus (io::DriveBus):
// the controlword 0x6040 and statusword 0x6041 bits, the state decoded from a statusword, and
// the RxPDO/TxPDO of one axis. Units are SI at the motor shaft (docs/drive-bus.md).
// Header only; everything here is real-time safe.

#include <array>
#include <cstdint>

namespace dartcatch::cia402 {

inline constexpr int kAxes = 6;

/// Controlword 0x6040 bits.
inline constexpr std::uint16_t kCwSwitchOn = 1u << 0;
inline constexpr std::uint16_t kCwEnableVoltage = 1u << 1;
inline constexpr std::uint16_t kCwQuickStop = 1u << 2;  ///< active low: 0 requests a quick stop
inline constexpr std::uint16_t kCwEnableOperation = 1u << 3;
inline constexpr std::uint16_t kCwFaultReset = 1u << 7;  ///< acts on its rising edge

/// The device control commands (CiA 402 Table "Device control commands").
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kDisableOperation = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kFaultReset = 0x0080;

/// Statusword 0x6041 bits.
inline constexpr std::uint16_t kSwReadyToSwitchOn = 1u << 0;
inline constexpr std::uint16_t kSwSwitchedOn = 1u << 1;
inline constexpr std::uint16_t kSwOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kSwFault = 1u << 3;
inline constexpr std::uint16_t kSwVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kSwQuickStop = 1u << 5;  ///< active low: 0 = quick stop active
inline constexpr std::uint16_t kSwSwitchOnDisabled = 1u << 6;
inline constexpr std::uint16_t kSwWarning = 1u << 7;
inline constexpr std::uint16_t kSwRemote = 1u << 9;
inline constexpr std::uint16_t kSwTargetReached = 1u << 10;
inline constexpr std::uint16_t kSwInternalLimit = 1u << 11;  ///< torque or current limit active

/// Modes of operation 0x6060 / display 0x6061.
inline constexpr std::int8_t kModeNone = 0;
inline constexpr std::int8_t kModeCyclicSyncTorque = 10;  ///< CST, the only mode supported

enum class State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

/// The standard statusword pattern of a state (bits 0–3, 5, 6; bit 4 "voltage enabled" is set
/// in the states that have the power stage's supply enabled).
[[nodiscard]] constexpr std::uint16_t statusword_bits(State s) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
      return 0x0000;
    case State::kSwitchOnDisabled:
      return 0x0040;
    case State::kReadyToSwitchOn:
      return 0x0031;
    case State::kSwitchedOn:
      return 0x0033;
    case State::kOperationEnabled:
      return 0x0037;
    case State::kQuickStopActive:
      return 0x0017;
    case State::kFaultReactionActive:
      return 0x001F;
    case State::kFault:
      return 0x0008;
  }
  return 0x0008;
}

/// Decodes the state from a statusword with the masks of CiA 402 (0x4F / 0x6F).
[[nodiscard]] constexpr State state_of(std::uint16_t sw) {
  if ((sw & 0x4F) == 0x00) return State::kNotReadyToSwitchOn;
  if ((sw & 0x4F) == 0x40) return State::kSwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return State::kReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return State::kSwitchedOn;
  if ((sw & 0x6F) == 0x27) return State::kOperationEnabled;
  if ((sw & 0x6F) == 0x07) return State::kQuickStopActive;
  if ((sw & 0x4F) == 0x0F) return State::kFaultReactionActive;
  return State::kFault;  // (sw & 0x4F) == 0x08 and every undefined pattern
}

[[nodiscard]] constexpr const char* to_string(State s) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case State::kSwitchOnDisabled:
      return "switch on disabled";
    case State::kReadyToSwitchOn:
      return "ready to switch on";
    case State::kSwitchedOn:
      return "switched on";
    case State::kOperationEnabled:
      return "operation enabled";
    case State::kQuickStopActive:
      return "quick stop active";
    case State::kFaultReactionActive:
      return "fault reaction active";
    case State::kFault:
      return "fault";
  }
  return "?";
}

/// The short name an operator display writes for a state (status bar, `dartcatch-cli console`):
/// OE, SO, RTSO, SOD, QS, FAULT; NRTSO and FRA for the two transient states.
[[nodiscard]] constexpr const char* short_name(State s) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
      return "NRTSO";
    case State::kSwitchOnDisabled:
      return "SOD";
    case State::kReadyToSwitchOn:
      return "RTSO";
    case State::kSwitchedOn:
      return "SO";
    case State::kOperationEnabled:
      return "OE";
    case State::kQuickStopActive:
      return "QS";
    case State::kFaultReactionActive:
      return "FRA";
    case State::kFault:
      return "FAULT";
  }
  return "?";
}

/// Master → drive, once per control cycle (RxPDO: 0x6040, 0x6060, 0x6071).
struct RxPdo {
  std::uint16_t controlword = 0;
  std::int8_t mode = kModeNone;
  double target_torque = 0.0;  ///< [N·m] at the motor shaft (an EtherCAT drive: ‰ of rated)
};

/// Error codes 0x603F (CiA 402 / EN 50325-4 classes) the drives report with a fault.
inline constexpr std::uint16_t kErrorExcessTorque = 0x8311;
inline constexpr std::uint16_t kErrorVelocity = 0x8400;  ///< speed controller
/// Life guard / heartbeat: the drive's watchdog saw no process data (its master went silent).
inline constexpr std::uint16_t kErrorCommunication = 0x8130;
inline constexpr std::uint16_t kErrorGeneric = 0x1000;

/// Drive → master (TxPDO: 0x6041, 0x6061, 0x6064, 0x606C, 0x6077, 0x603F).
struct TxPdo {
  std::uint16_t statusword = 0;
  std::int8_t mode_display = kModeNone;
  std::int32_t position = 0;     ///< encoder [counts], wraps modulo 2³²
  double velocity = 0.0;         ///< the drive's filtered velocity estimate [rad/s]
  double torque = 0.0;           ///< actual torque [N·m]
  std::uint16_t error_code = 0;  ///< 0x603F, 0 without fault
};

using RxArray = std::array<RxPdo, kAxes>;
using TxArray = std::array<TxPdo, kAxes>;

/// The motor angle [rad] of an encoder reading with `counts_per_rev` counts per revolution.
/// Wrap-around of the 32-bit counter is not unwrapped here (2³¹ counts ≫ a winch's travel).
[[nodiscard]] constexpr double counts_to_rad(std::int32_t counts, long counts_per_rev) {
  return static_cast<double>(counts) * (2.0 * 3.14159265358979323846) /
         static_cast<double>(counts_per_rev);
}

}  // namespace dartcatch::cia402
