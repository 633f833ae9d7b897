#pragma once
// Conversion of the NatNet server's tick stamps to the engine's one monotonic clock
// (common/clock.hpp monotonic_ns(), int64 nanoseconds). Model and error budget: docs/natnet.md
// "Clock conversion".
//
// Two estimates of a frame's mid-exposure time t_j on the local clock:
//  1. Echo-synchronised (preferred): NAT_ECHOREQUEST carries the local send time t0, the reply
//     the server's tick clock T at its handling and arrives at t1 (§3.3, Cristian's algorithm).
//     offset = (t0 + t1)/2 − T/f; of the last kEchoWindow pairs the one with the smallest round
//     trip t1 − t0 is used. Then t_j = MidExposure/f + offset. Error ≤ RTT/2 of that pair plus
//     the clock drift since it (the tick frequency is the server's nominal one).
//  2. Arrival-based (before the first echo, or without MidExposure): t_j = arrival −
//     (Transmit − MidExposure)/f, i.e. the arrival minus the server's system latency (§6.6,
//     SC43). It is late by the network and receive-path delay, which it cannot see (≥ 0).
// Real-time safe: no allocation, no exceptions.

#include <array>
#include <cstdint>

#include "io/natnet/protocol.hpp"

namespace dartcatch::io::natnet {

/// Latencies of one frame, from its tick stamps (§6.6).
struct FrameLatency {
  bool has_system = false;   ///< MidExposure ≠ 0 (SC43: only then is it "available")
  double system = 0.0;       ///< (Transmit − MidExposure)/f [s]
  double software = 0.0;     ///< (Transmit − DataReceived)/f [s]
  bool has_transit = false;  ///< echo-synchronised: transit is known
  double transit = 0.0;      ///< arrival − Transmit on the local clock [s] (sync error ± RTT/2)
  double total = 0.0;        ///< arrival − capture time [s]
};

/// Times of one frame on the engine's clock.
struct FrameTime {
  std::int64_t capture_ns = 0;  ///< estimated mid-exposure t_j [ns]
  std::int64_t arrival_ns = 0;  ///< when the datagram was received [ns]
  bool synchronised = false;    ///< capture_ns from the echo-synchronised model (1), else (2)
  FrameLatency latency;
};

class ServerClock {
 public:
  static constexpr int kEchoWindow = 16;

  /// Ticks per second from NAT_SERVERINFO; 0 means unknown (then only arrival times are known).
  void set_frequency(std::uint64_t ticks_per_second);
  [[nodiscard]] std::uint64_t frequency() const { return frequency_; }

  /// One echo pair: sent at t0_ns, answered with server_ticks, received at t1_ns (local clock).
  /// Pairs with t1 < t0 are ignored.
  void add_echo(std::int64_t t0_ns, std::int64_t t1_ns, std::uint64_t server_ticks);
  [[nodiscard]] bool synchronised() const { return best_ >= 0; }
  /// Round trip of the pair in use [ns] (−1 if not synchronised): the sync error is ≤ half.
  [[nodiscard]] std::int64_t round_trip_ns() const;
  /// Server ticks → local clock [ns] (requires synchronised()).
  [[nodiscard]] std::int64_t to_local_ns(std::uint64_t ticks) const;
  /// Server ticks → seconds of the server's clock, exact to 1 ns for any 64-bit tick count.
  [[nodiscard]] std::int64_t ticks_to_ns(std::uint64_t ticks) const;

  /// Capture time and latencies of a frame that arrived at `arrival_ns`.
  [[nodiscard]] FrameTime frame_time(const FrameSuffix& suffix, std::int64_t arrival_ns) const;

  void reset();

 private:
  struct Echo {
    std::int64_t rtt_ns = 0;
    std::int64_t offset_ns = 0;  ///< local − server [ns]
  };
  std::uint64_t frequency_ = 0;
  std::array<Echo, kEchoWindow> echoes_{};
  int count_ = 0;
  int next_ = 0;
  int best_ = -1;
};

}  // namespace dartcatch::io::natnet
