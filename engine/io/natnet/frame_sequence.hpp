#pragma once
// Which NatNet frames are new: the frame number judged together with the frame's time stamp
// (docs/natnet.md "Which frames are new"). One step per decoded frame, injected times, no
// clock or socket inside; real-time safe (no allocation, no exceptions).
//
// A frame is *consistent* with the last accepted one when its time stamp advanced by as many
// frame periods as its number did, to within half a period:
//
//     |Δt − Δn·T| ≤ kTolerance·T,   kTolerance = 0.5,
//
// Δn = frame number − last accepted number, Δt = FrameSuffix::timestamp difference [s] (Motive's
// time stamp steps by exactly 1/rate per frame, shared/spec/natnet.md §6.6 [CAP]), T the frame
// period [s]. Half a period is the largest tolerance under which Δt names exactly one Δn
// (round(Δt/T) = Δn); it absorbs time-stamp jitter of up to T/2. T is measured from the stream:
// the first accepted pair with Δn ≥ 1 and Δt > 0 gives Δt/Δn, later pairs with Δn = 1 refine
// it (running mean, weight 1/8); only values in [kMinPeriod, kMaxPeriod] count. That is the rate
// the server streams at, stamped into every frame; natnet.yaml has no rate, and Motive's
// "FrameRate" reply (§3.3) would be one more thing to trust and could disagree with the
// stream. While T is unknown (the first two frames, or a server whose time stamps do not
// advance) consistency falls back to |Δn| < kReorderWindow.
//
// Verdicts:
//   consistent, Δn ≥ 1                     → kNext (accepted; Δn − 1 frames were missed)
//   consistent, −kReorderWindow < Δn ≤ 0   → kStale (a duplicate or reordered frame: dropped)
//   anything else                          → kInconsistent (dropped, *not* believed: the last
//                                            accepted frame stays the reference, so one bogus
//                                            frame numbered +999 cannot make the real ones stale)
// A server that really restarted (or looped a take) sends frames that are inconsistent with the
// old reference but consistent among themselves. After kResyncFrames such frames in a row —
// each with Δn ≥ 1 and Δt ≥ 0 after the previous one — and no accepted frame for at least
// kResyncPeriods·T of arrival time, the last of them is accepted as kResync and becomes the
// reference (T measured again from that pair). A genuine stream keeps delivering consistent
// frames, and each accepted frame clears the chain, so interleaved bogus frames never resync.

#include <cstdint>

namespace dartcatch::io::natnet {

enum class SequenceVerdict : std::uint8_t {
  kFirst,         ///< first frame since reset(): accepted, the reference
  kNext,          ///< newer and consistent: accepted
  kStale,         ///< not newer (duplicate or reordered): dropped
  kInconsistent,  ///< number and time stamp disagree: dropped, not believed
  kResync,        ///< confirmed restart of the server's sequence: accepted, new reference
};

/// One decoded frame as the sequence sees it.
struct SequenceInput {
  std::int32_t frame_number = 0;
  double timestamp = 0;         ///< FrameSuffix::timestamp [s]
  std::int64_t arrival_ns = 0;  ///< local receive time [ns]
};

class FrameSequence {
 public:
  static constexpr double kTolerance = 0.5;             ///< of a frame period
  static constexpr std::int64_t kReorderWindow = 1000;  ///< frames back that count as stale
  static constexpr int kResyncFrames = 2;
  static constexpr double kResyncPeriods = 2.0;
  static constexpr double kMinPeriod = 1e-4;  ///< 10 kHz [s]
  static constexpr double kMaxPeriod = 1.0;   ///< 1 Hz [s]

  /// Forgets the reference and the measured period (a fresh connect).
  void reset();

  [[nodiscard]] SequenceVerdict step(const SequenceInput& in);

  /// Frame period in use [s]; 0 = unknown.
  [[nodiscard]] double period() const { return period_; }
  /// Frame numbers skipped by the last kNext (Δn − 1), else 0.
  [[nodiscard]] std::int64_t skipped() const { return skipped_; }
  [[nodiscard]] std::int32_t last_frame_number() const { return ref_.frame_number; }

 private:
  /// True if `b` is consistent with `a` (see the header comment); `dn` = b − a.
  [[nodiscard]] bool consistent(const SequenceInput& a, const SequenceInput& b,
                                std::int64_t dn) const;
  void learn_period(const SequenceInput& a, const SequenceInput& b, std::int64_t dn, bool fresh);

  bool have_ref_ = false;
  SequenceInput ref_;
  SequenceInput chain_;  ///< last frame of the current chain of inconsistent frames
  int chain_length_ = 0;
  double period_ = 0;  ///< measured [s]
  std::int64_t skipped_ = 0;
};

}  // namespace dartcatch::io::natnet
