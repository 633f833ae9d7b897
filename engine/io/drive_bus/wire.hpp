#pragma once
// The UDP drive-bus protocol (docs/drive-bus.md): one datagram per control cycle in each
// direction, little endian, packed, fixed sizes.
//
//   header (24 bytes): u32 magic "DCDB" (0x42444344) · u16 version (1) · u8 kind
//                      (1 command, 2 feedback) · u8 axis count (6) · u32 sequence · u32 ack ·
//                      u64 cycle
//   command  = header + 6 × {u16 controlword · i8 mode · u8 0 · f64 target torque [N·m]}
//            = 24 + 6·12 = 96 bytes
//   feedback = header + 6 × {u16 statusword · i8 mode display · u8 0 · i32 position [counts] ·
//                            f64 velocity [rad/s] · f64 torque [N·m] · u16 error code · u16 0}
//            = 24 + 6·28 = 192 bytes
//
// A datagram of any other size, magic, version, kind or axis count, with non-zero reserved
// bytes or with a non-finite number is malformed. Real-time safe: no allocation, no exceptions.

#include <cstddef>
#include <cstdint>
#include <span>

#include "common/cia402.hpp"

namespace dartcatch::io {

inline constexpr std::uint32_t kBusMagic = 0x42444344;  // bytes 'D' 'C' 'D' 'B'
inline constexpr std::uint16_t kBusVersion = 1;
inline constexpr std::size_t kBusHeaderSize = 24;
inline constexpr std::size_t kCommandAxisSize = 12;
inline constexpr std::size_t kFeedbackAxisSize = 28;
inline constexpr std::size_t kCommandSize = kBusHeaderSize + cia402::kAxes * kCommandAxisSize;
inline constexpr std::size_t kFeedbackSize = kBusHeaderSize + cia402::kAxes * kFeedbackAxisSize;
static_assert(kCommandSize == 96 && kFeedbackSize == 192);

enum class BusKind : std::uint8_t { kCommand = 1, kFeedback = 2 };

struct BusHeader {
  BusKind kind = BusKind::kCommand;
  std::uint32_t sequence = 0;  ///< the sender's datagram counter (+1 per datagram, wraps)
  std::uint32_t ack = 0;       ///< feedback: sequence of the newest command received; command: of
                               ///< the newest feedback received
  std::uint64_t cycle = 0;     ///< the sender's cycle counter (engine: control cycles; simulator:
                               ///< drive cycles advanced)
};

enum class WireStatus : std::uint8_t {
  kOk,
  kWrongSize,
  kBadMagic,
  kBadVersion,
  kBadKind,
  kBadAxisCount,
  kBadValue,  ///< non-zero reserved byte or non-finite number
};

[[nodiscard]] const char* to_string(WireStatus s);

/// Encoders write exactly kCommandSize / kFeedbackSize bytes into `out` (which must hold them;
/// returns 0 otherwise) and return the size.
std::size_t encode_command(std::uint32_t sequence, std::uint32_t ack, std::uint64_t cycle,
                           const cia402::RxArray& rx, std::span<std::uint8_t> out);
std::size_t encode_feedback(std::uint32_t sequence, std::uint32_t ack, std::uint64_t cycle,
                            const cia402::TxArray& tx, std::span<std::uint8_t> out);

/// Decoders check everything before they write: on failure `header` and the PDOs are unchanged.
[[nodiscard]] WireStatus decode_command(std::span<const std::uint8_t> in, BusHeader& header,
                                        cia402::RxArray& rx);
[[nodiscard]] WireStatus decode_feedback(std::span<const std::uint8_t> in, BusHeader& header,
                                         cia402::TxArray& tx);

/// True if sequence `s` is newer than `last` (serial-number arithmetic modulo 2³²).
[[nodiscard]] constexpr bool sequence_newer(std::uint32_t s, std::uint32_t last) {
  return static_cast<std::int32_t>(s - last) > 0;
}

}  // namespace dartcatch::io
