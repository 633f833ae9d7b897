// Clock conversion (engine/io/natnet/clock.hpp, docs/natnet.md "Clock conversion"): exact tick
// arithmetic, Cristian's offset from echo pairs with the smallest round trip, and the error
// bounds the model claims (sync error ≤ RTT/2; arrival-based estimate late by the transit).

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <random>

#include "io/natnet/clock.hpp"
#include "io/natnet/natnet_params.hpp"

namespace dartcatch::io::natnet {
namespace {

TEST(NatNetClock, TicksToNanosecondsIsExact) {
  ServerClock c;
  c.set_frequency(3312787);  // [CAP]
  EXPECT_EQ(c.ticks_to_ns(3312787), 1'000'000'000);
  EXPECT_EQ(c.ticks_to_ns(0), 0);
  // 1416497748722 ticks = 427585 s + 1174327 ticks = 427585.354485… s (floor to the ns).
  const std::uint64_t t = 1416497748722u;
  const long double exact = static_cast<long double>(t) * 1e9L / 3312787.0L;
  EXPECT_NEAR(static_cast<long double>(c.ticks_to_ns(t)), exact, 1.0L);
  c.set_frequency(10'000'000);
  EXPECT_EQ(c.ticks_to_ns(UINT64_MAX / 1000), static_cast<std::int64_t>(UINT64_MAX / 1000 * 100));
  ServerClock unknown;
  EXPECT_EQ(unknown.ticks_to_ns(12345), 0);
}

RC_GTEST_PROP(NatNetClock, EchoSyncErrorWithinHalfRoundTrip, (std::uint32_t seed)) {
  // A server clock that runs at f ticks/s with an unknown offset; echo pairs with random,
  // asymmetric delays. The recovered mid-exposure time is within RTT_min/2 of the truth.
  std::mt19937_64 rng(seed);
  const std::uint64_t f = 1'000'000 + rng() % 20'000'000;
  const std::int64_t offset_ns = static_cast<std::int64_t>(rng() % 1'000'000'000'000ull);
  auto server_ticks = [&](std::int64_t local_ns) {
    return static_cast<std::uint64_t>(static_cast<long double>(local_ns + offset_ns) *
                                      static_cast<long double>(f) / 1e9L);
  };
  ServerClock c;
  c.set_frequency(f);
  std::int64_t t = 5'000'000'000;
  std::int64_t best_rtt = INT64_MAX;
  for (int k = 0; k < 40; ++k) {
    const auto up = static_cast<std::int64_t>(20'000 + rng() % 2'000'000);
    const auto down = static_cast<std::int64_t>(20'000 + rng() % 2'000'000);
    const std::uint64_t ticks = server_ticks(t + up);
    c.add_echo(t, t + up + down, ticks);
    if (k >= 40 - ServerClock::kEchoWindow) best_rtt = std::min(best_rtt, up + down);
    t += 250'000'000;
  }
  RC_ASSERT(c.synchronised());
  RC_ASSERT(c.round_trip_ns() == best_rtt);
  const std::int64_t truth = t - 3'000'000;
  FrameSuffix x;
  x.mid_exposure_ticks = server_ticks(truth);
  x.data_received_ticks = server_ticks(truth + 2'000'000);
  x.transmit_ticks = server_ticks(truth + 2'500'000);
  const FrameTime ft = c.frame_time(x, t + 1'000'000);
  RC_ASSERT(ft.synchronised);
  const std::int64_t err = ft.capture_ns - truth;
  const std::int64_t bound = best_rtt / 2 + 2 + static_cast<std::int64_t>(2e9 / f);
  if (std::abs(err) > bound) {
    RC_FAIL("seed " + std::to_string(seed) + ": error " + std::to_string(err) + " ns > " +
            std::to_string(bound));
  }
  RC_ASSERT(std::abs(ft.latency.system - 0.0025) < 1e-6 + 2.0 / static_cast<double>(f));
}

TEST(NatNetClock, ArrivalBasedBeforeFirstEcho) {
  ServerClock c;
  c.set_frequency(10'000'000);
  FrameSuffix x;
  x.mid_exposure_ticks = 1'000'000;   // 0.1 s
  x.data_received_ticks = 1'040'000;  // +4 ms
  x.transmit_ticks = 1'045'000;       // +4.5 ms
  const FrameTime t = c.frame_time(x, 7'000'000'000);
  EXPECT_FALSE(t.synchronised);
  EXPECT_EQ(t.capture_ns, 7'000'000'000 - 4'500'000);  // arrival − system latency
  EXPECT_NEAR(t.latency.system, 0.0045, 1e-12);
  EXPECT_NEAR(t.latency.software, 0.0005, 1e-12);
  EXPECT_FALSE(t.latency.has_transit);
  // Without MidExposure (SC43: system latency "not available") the arrival time is all we know.
  x.mid_exposure_ticks = 0;
  const FrameTime u = c.frame_time(x, 7'000'000'000);
  EXPECT_FALSE(u.latency.has_system);
  EXPECT_EQ(u.capture_ns, 7'000'000'000);
  // Nonsense stamps (transmit before exposure) never produce a capture after the arrival.
  x.mid_exposure_ticks = 2'000'000;
  const FrameTime v = c.frame_time(x, 7'000'000'000);
  EXPECT_LE(v.capture_ns, 7'000'000'000);
}

TEST(NatNetClock, BadEchoPairsAreIgnored) {
  ServerClock c;
  c.add_echo(0, 10, 5);  // no frequency yet
  EXPECT_FALSE(c.synchronised());
  c.set_frequency(1000);
  c.add_echo(100, 50, 5);  // received before sent
  EXPECT_FALSE(c.synchronised());
  c.add_echo(100, 150, 5);
  EXPECT_TRUE(c.synchronised());
  c.set_frequency(2000);  // a new server: start over
  EXPECT_FALSE(c.synchronised());
}

TEST(NatNetMapping, YUpToRobotAndCameraFrame) {
  CoordinateMapping m;
  // Motive Z-up (x, y, z) → robot (x right, y up, z towards the thrower): y_r = z_m, z_r = −y_m.
  m.rotation << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  m.offset = Vec3(0.0, -1.73, 0.0);
  m.scale = 1.0;
  const Vec3 r = m.apply({0.5f, 2.0f, 1.73f});
  EXPECT_NEAR(r.x(), 0.5, 1e-7);
  EXPECT_NEAR(r.y(), 0.0, 1e-6);
  EXPECT_NEAR(r.z(), -2.0, 1e-7);

  auto frame = std::make_unique<Frame>();
  frame->frame_number = 9;
  frame->labeled_count = kMaxFrameMarkers + 3;
  for (int i = 0; i < frame->labeled_count; ++i) {
    Marker& mk = frame->labeled_markers[static_cast<std::size_t>(i)];
    mk.id = i;
    mk.position = {0.0f, 0.0f, static_cast<float>(i)};
    mk.size = 0.02f;
    mk.residual = 0.0003f;
    mk.params = i == 1 ? kMarkerOccluded : 0;
  }
  FrameTime t;
  t.capture_ns = 111;
  t.arrival_ns = 222;
  CameraFrame out;
  EXPECT_EQ(to_camera_frame(*frame, t, m, out), 3);  // 3 markers beyond the capacity
  EXPECT_EQ(out.count, kMaxFrameMarkers);
  EXPECT_EQ(out.frame_number, 9);
  EXPECT_EQ(out.capture_time_ns, 111);
  EXPECT_EQ(out.arrival_time_ns, 222);
  EXPECT_NEAR(out.markers[5].position.y(), 5.0 - 1.73, 1e-6);
  EXPECT_NEAR(out.markers[5].size, 0.02, 1e-8);
  EXPECT_NEAR(out.markers[5].residual, 0.0003, 1e-9);
  EXPECT_TRUE(out.markers[5].has(dartcatch::kMarkerHasId));
  EXPECT_FALSE(out.markers[5].has(dartcatch::kMarkerOccluded));
  EXPECT_TRUE(out.markers[1].has(dartcatch::kMarkerOccluded));
}

}  // namespace
}  // namespace dartcatch::io::natnet
