#include "io/natnet/frame_sequence.hpp"

#include <cmath>

namespace dartcatch::io::natnet {

void FrameSequence::reset() {
  have_ref_ = false;
  chain_length_ = 0;
  period_ = 0;
  skipped_ = 0;
}

bool FrameSequence::consistent(const SequenceInput& a, const SequenceInput& b,
                               std::int64_t dn) const {
  const double t = period();
  if (!(t > 0)) return dn < kReorderWindow && dn > -kReorderWindow;
  const double dt = b.timestamp - a.timestamp;
  // NaN or infinite stamps compare false: inconsistent.
  return std::abs(dt - static_cast<double>(dn) * t) <= kTolerance * t;
}

void FrameSequence::learn_period(const SequenceInput& a, const SequenceInput& b, std::int64_t dn,
                                 bool fresh) {
  if (dn < 1) return;
  const double t = (b.timestamp - a.timestamp) / static_cast<double>(dn);
  if (!(t >= kMinPeriod && t <= kMaxPeriod)) return;  // also NaN
  if (fresh || !(period_ > 0)) {
    period_ = t;
  } else if (dn == 1) {
    period_ += (t - period_) / 8.0;
  }
}

SequenceVerdict FrameSequence::step(const SequenceInput& in) {
  skipped_ = 0;
  if (!have_ref_) {
    have_ref_ = true;
    ref_ = in;
    chain_length_ = 0;
    return SequenceVerdict::kFirst;
  }
  const std::int64_t dn = static_cast<std::int64_t>(in.frame_number) - ref_.frame_number;
  if (consistent(ref_, in, dn)) {
    if (dn >= 1) {
      learn_period(ref_, in, dn, false);
      skipped_ = dn - 1;
      ref_ = in;
      chain_length_ = 0;
      return SequenceVerdict::kNext;
    }
    if (dn > -kReorderWindow) return SequenceVerdict::kStale;
  }
  // Not believed. Does it continue a chain of frames that agree among themselves?
  const std::int64_t dc = static_cast<std::int64_t>(in.frame_number) - chain_.frame_number;
  const bool continues = chain_length_ > 0 && dc >= 1 && in.timestamp >= chain_.timestamp;
  const SequenceInput previous = chain_;
  chain_length_ = continues ? chain_length_ + 1 : 1;
  chain_ = in;
  const double gap_s = 1e-9 * static_cast<double>(in.arrival_ns - ref_.arrival_ns);
  if (chain_length_ >= kResyncFrames && gap_s >= kResyncPeriods * period()) {
    learn_period(previous, in, dc, true);
    ref_ = in;
    chain_length_ = 0;
    return SequenceVerdict::kResync;
  }
  return SequenceVerdict::kInconsistent;
}

}  // namespace dartcatch::io::natnet
