#include "io/natnet/clock.hpp"

#include <cstdint>

namespace dartcatch::io::natnet {
namespace {

// Tick stamps come from the network: every sum saturates instead of overflowing.
std::int64_t sat_add(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) return b > 0 ? INT64_MAX : INT64_MIN;
  return r;
}
std::int64_t sat_sub(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_sub_overflow(a, b, &r)) return b < 0 ? INT64_MAX : INT64_MIN;
  return r;
}

}  // namespace

void ServerClock::set_frequency(std::uint64_t ticks_per_second) {
  if (ticks_per_second != frequency_) reset();
  frequency_ = ticks_per_second;
}

void ServerClock::reset() {
  count_ = 0;
  next_ = 0;
  best_ = -1;
}

std::int64_t ServerClock::ticks_to_ns(std::uint64_t ticks) const {
  if (frequency_ == 0) return 0;
  const std::uint64_t s = ticks / frequency_;
  const std::uint64_t rem = ticks % frequency_;
  constexpr std::uint64_t kExactLimit = UINT64_MAX / 1'000'000'000u;  // rem·1e9 fits: f < 1.8e10
  const std::uint64_t ns = frequency_ <= kExactLimit
                               ? rem * 1'000'000'000u / frequency_
                               : static_cast<std::uint64_t>(static_cast<long double>(rem) * 1e9L /
                                                            static_cast<long double>(frequency_));
  constexpr std::uint64_t kMaxSeconds = INT64_MAX / 1'000'000'000 - 1;
  if (s > kMaxSeconds) return INT64_MAX;  // ≈ 292 years: only a hostile stamp gets here
  return static_cast<std::int64_t>(s * 1'000'000'000u + ns);
}

void ServerClock::add_echo(std::int64_t t0_ns, std::int64_t t1_ns, std::uint64_t server_ticks) {
  if (frequency_ == 0 || t1_ns < t0_ns) return;
  Echo& e = echoes_[static_cast<std::size_t>(next_)];
  e.rtt_ns = sat_sub(t1_ns, t0_ns);
  e.offset_ns = sat_sub(t0_ns + e.rtt_ns / 2, ticks_to_ns(server_ticks));
  next_ = (next_ + 1) % kEchoWindow;
  if (count_ < kEchoWindow) ++count_;
  // The newest of the pairs with the smallest round trip in the window.
  best_ = -1;
  for (int k = 0; k < count_; ++k) {
    const int i = (next_ - 1 - k + 2 * kEchoWindow) % kEchoWindow;
    if (best_ < 0 || echoes_[static_cast<std::size_t>(i)].rtt_ns <
                         echoes_[static_cast<std::size_t>(best_)].rtt_ns) {
      best_ = i;
    }
  }
}

std::int64_t ServerClock::round_trip_ns() const {
  return best_ < 0 ? -1 : echoes_[static_cast<std::size_t>(best_)].rtt_ns;
}

std::int64_t ServerClock::to_local_ns(std::uint64_t ticks) const {
  const std::int64_t off = best_ < 0 ? 0 : echoes_[static_cast<std::size_t>(best_)].offset_ns;
  return sat_add(ticks_to_ns(ticks), off);
}

FrameTime ServerClock::frame_time(const FrameSuffix& x, std::int64_t arrival_ns) const {
  FrameTime t;
  t.arrival_ns = arrival_ns;
  t.capture_ns = arrival_ns;
  if (frequency_ == 0) return t;
  const auto seconds = [](std::int64_t ns) { return 1e-9 * static_cast<double>(ns); };
  FrameLatency& l = t.latency;
  if (x.transmit_ticks >= x.data_received_ticks) {
    l.software = seconds(ticks_to_ns(x.transmit_ticks - x.data_received_ticks));
  }
  l.has_system = x.mid_exposure_ticks != 0 && x.transmit_ticks >= x.mid_exposure_ticks;
  if (l.has_system) l.system = seconds(ticks_to_ns(x.transmit_ticks - x.mid_exposure_ticks));
  if (synchronised() && x.transmit_ticks != 0) {
    l.has_transit = true;
    l.transit = seconds(sat_sub(arrival_ns, to_local_ns(x.transmit_ticks)));
  }
  if (synchronised() && l.has_system) {
    t.synchronised = true;
    t.capture_ns = to_local_ns(x.mid_exposure_ticks);
  } else if (l.has_system) {
    t.capture_ns = sat_sub(arrival_ns, ticks_to_ns(x.transmit_ticks - x.mid_exposure_ticks));
  }
  l.total = seconds(sat_sub(arrival_ns, t.capture_ns));
  return t;
}

}  // namespace dartcatch::io::natnet
