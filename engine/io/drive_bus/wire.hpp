#pragma once
// The UDP drive-bus protocol (docs/drive-bus.md): one datagram per control cycle in each
// direction, little endian, packed, fixed sizes.
//
//   header (32 bytes): u32 magic "DCDB" (0x42444344) · u16 version (2) · u8 kind
//                      (1 command, 2 feedback) · u8 axis count (6) · u64 session · u32 sequence ·
//                      u32 ack · u64 cycle
//   command  = header + 6 × {u16 controlword · i8 mode · u8 0 · f64 target torque [N·m]}
//            = 32 + 6·12 = 104 bytes
//   feedback = header + 6 × {u16 statusword · i8 mode display · u8 0 · i32 position [counts] ·
//                            f64 velocity [rad/s] · f64 torque [N·m] · u16 error code · u16 0}
//            = 32 + 6·28 = 200 bytes
//
// The session is the engine's random id of this bus connection (never 0): a command carries the
// sender's, a feedback the session it answers. Version 1 (24-byte header, no session) is not
// accepted.
//
// A datagram of any other size, magic, version, kind or axis count, with session 0, non-zero
// reserved bytes or a non-finite number is malformed. Real-time safe: no allocation, no
// exceptions.

#include <cstddef>
#include <cstdint>
#include <span>

#include "common/cia402.hpp"

namespace dartcatch::io {

inline constexpr std::uint32_t kBusMagic = 0x42444344;  // bytes 'D' 'C' 'D' 'B'
inline constexpr std::uint16_t kBusVersion = 2;         // 2: the session id (issue 14)
inline constexpr std::size_t kBusHeaderSize = 32;
inline constexpr std::size_t kCommandAxisSize = 12;
inline constexpr std::size_t kFeedbackAxisSize = 28;
inline constexpr std::size_t kCommandSize = kBusHeaderSize + cia402::kAxes * kCommandAxisSize;
inline constexpr std::size_t kFeedbackSize = kBusHeaderSize + cia402::kAxes * kFeedbackAxisSize;
static_assert(kCommandSize == 104 && kFeedbackSize == 200);

enum class BusKind : std::uint8_t { kCommand = 1, kFeedback = 2 };

struct BusHeader {
  BusKind kind = BusKind::kCommand;
  std::uint64_t session = 0;   ///< the engine's session id (command: its own; feedback: the one
                               ///< answered); never 0 on the wire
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
/// returns 0 otherwise) and return the size. `header.kind` is ignored (the function sets it).
std::size_t encode_command(const BusHeader& header, const cia402::RxArray& rx,
                           std::span<std::uint8_t> out);
std::size_t encode_feedback(const BusHeader& header, const cia402::TxArray& tx,
                            std::span<std::uint8_t> out);

/// Decoders check everything before they write: on failure `header` and the PDOs are unchanged.
[[nodiscard]] WireStatus decode_command(std::span<const std::uint8_t> in, BusHeader& header,
                                        cia402::RxArray& rx);
[[nodiscard]] WireStatus decode_feedback(std::span<const std::uint8_t> in, BusHeader& header,
                                         cia402::TxArray& tx);

/// True if sequence `s` is newer than `last` (serial-number arithmetic modulo 2³²).
[[nodiscard]] constexpr bool sequence_newer(std::uint32_t s, std::uint32_t last) {
  return static_cast<std::int32_t>(s - last) > 0;
}

/// How a received sequence number `s` relates to the last accepted `last`, given the window.
enum class SequenceVerdict : std::uint8_t {
  kNext,  ///< newer by 1..window: accept (s − last − 1 datagrams were lost)
  kOld,   ///< equal or older: a duplicate or a late datagram, drop
  kJump,  ///< newer by more than `window`: not believed, drop (the last stays the reference)
};

[[nodiscard]] constexpr SequenceVerdict judge_sequence(std::uint32_t s, std::uint32_t last,
                                                       std::uint32_t window) {
  if (!sequence_newer(s, last)) return SequenceVerdict::kOld;
  return s - last <= window ? SequenceVerdict::kNext : SequenceVerdict::kJump;
}

}  // namespace dartcatch::io
