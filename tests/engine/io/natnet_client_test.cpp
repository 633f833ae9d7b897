// The real NatNetClient against a Motive-like loopback server (natnet_test_util.hpp) over
// 127.0.0.1: handshake, keep-alive, echo clock sync, unicast and multicast streaming for every
// bitstream version, the bitstream request, foreign hosts, garbage, lost stream and timeouts.
// Every loop is bounded; the server thread stops by itself.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "io/natnet/client.hpp"
#include "natnet_test_util.hpp"

namespace dartcatch::test::natnet {
namespace {

using std::chrono::milliseconds;

TEST(NatNetClient, UnicastEveryVersion) {
  for (const Version v : all_versions()) {
    SCOPED_TRACE("bitstream " + to_string(v));
    ServerOptions opt;
    opt.version = v;
    LoopbackServer server(opt);
    NatNetClient client(test_params(server.command_port()));
    ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
    EXPECT_EQ(client.bitstream(), v);
    EXPECT_EQ(client.server_info().name(), "Motive");
    EXPECT_EQ(client.server_info().clock_frequency, opt.frequency);
    std::int32_t last = -1;
    double worst_sync_error = 0;
    int synced = 0;
    const int n = receive_frames(client, 60, [&](const Frame& f, const FrameTime& t) {
      EXPECT_GT(f.frame_number, last);
      last = f.frame_number;
      ASSERT_EQ(f.labeled_count, opt.markers);
      EXPECT_EQ(f.labeled_markers[1].id, (5 << 16) | 2);
      EXPECT_FLOAT_EQ(f.labeled_markers[1].position[0], 0.1f);
      EXPECT_NEAR(t.latency.system, opt.system_latency, 1e-6);
      EXPECT_NEAR(t.latency.software, opt.software_latency, 1e-6);
      // The mid-exposure mapped onto the local clock precedes the arrival — up to the clock
      // estimate's own error, Cristian's bound below (on a loaded machine the round trip, and so
      // the bound, can exceed the true transit of the frame: seen 97 µs over once).
      EXPECT_LE(
          static_cast<double>(t.capture_ns),
          static_cast<double>(t.arrival_ns) +
              (t.synchronised ? 0.5 * static_cast<double>(client.clock().round_trip_ns()) + 200.0
                              : 0.0));
      if (t.synchronised) {
        ++synced;
        const std::int64_t truth = server.ticks_to_local_ns(f.suffix.mid_exposure_ticks);
        worst_sync_error =
            std::max(worst_sync_error, std::abs(static_cast<double>(t.capture_ns - truth)));
        // Cristian's bound: half the round trip of the echo in use (plus 1 tick of rounding).
        EXPECT_LE(std::abs(static_cast<double>(t.capture_ns - truth)),
                  0.5 * static_cast<double>(client.clock().round_trip_ns()) + 200.0);
      }
    });
    EXPECT_EQ(n, 60);
    EXPECT_GT(synced, 0);
    // The absolute error depends on the machine's load (RTT); the bound above is what holds.
    std::printf("bitstream %s: worst capture-time error %.0f ns, RTT in use %lld ns\n",
                to_string(v).c_str(), worst_sync_error,
                static_cast<long long>(client.clock().round_trip_ns()));
    EXPECT_GT(server.keepalives.load(), 0);  // unicast keep-alive
    EXPECT_GT(server.echoes.load(), 0);
    EXPECT_EQ(client.stats().decode.failures(), 0u);
    EXPECT_EQ(client.stats().foreign_host, 0u);
  }
}

TEST(NatNetClient, MulticastOnLoopback) {
  // 239.255.42.99 with IP_MULTICAST_LOOP on 127.0.0.1 works in this sandbox (docs/natnet.md).
  for (const Version v : {Version{3, 0, 0, 0}, Version{4, 1, 0, 0}}) {
    SCOPED_TRACE("bitstream " + to_string(v));
    ServerOptions opt;
    opt.version = v;
    opt.multicast = true;
    opt.client_data_port = free_udp_port();
    LoopbackServer server(opt);
    NatNetClient client(
        test_params(server.command_port(), Transport::kMulticast, opt.client_data_port));
    ASSERT_EQ(client.local_data_port(), opt.client_data_port);
    ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
    const int n = receive_frames(client, 30, [&](const Frame& f, const FrameTime&) {
      EXPECT_EQ(f.labeled_count, opt.markers);
    });
    EXPECT_EQ(n, 30);
    EXPECT_EQ(server.keepalives.load(), 0);  // keep-alive is for unicast only (§1)
    EXPECT_GT(server.echoes.load(), 0);
  }
}

TEST(NatNetClient, BitstreamRequestInUnicast) {
  ServerOptions opt;
  opt.version = {4, 1, 0, 0};
  LoopbackServer server(opt);
  NatNetParams p = test_params(server.command_port());
  p.bitstream = {4, 0, 0, 0};
  NatNetClient client(p);
  ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
  EXPECT_EQ(client.bitstream(), (Version{4, 0, 0, 0}));
  EXPECT_GE(server.requests.load(), 1);
  EXPECT_EQ(receive_frames(client, 10, [](const Frame&, const FrameTime&) {}), 10);
  EXPECT_EQ(client.stats().decode.failures(), 0u);
}

TEST(NatNetClient, ForeignHostAndGarbageAreDroppedAndCounted) {
  LoopbackServer server(ServerOptions{});
  NatNetClient client(test_params(server.command_port()));
  ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
  ASSERT_EQ(receive_frames(client, 5, [](const Frame&, const FrameTime&) {}), 5);
  // A valid frame with a huge frame number from 127.0.0.2: must be ignored.
  auto f = std::make_unique<Frame>();
  f->frame_number = 1 << 30;
  std::vector<std::uint8_t> bytes(1024);
  bytes.resize(encode_frame(*f, {3, 0, 0, 0}, bytes));
  server.send_raw_from("127.0.0.2", bytes);
  // Garbage from the server's own address: counted as malformed.
  server.send_raw({7, 0, 200, 0, 1, 2, 3});
  server.send_raw(std::vector<std::uint8_t>(3, 0xFF));
  server.send_raw({42, 0, 0, 0});
  bool saw_foreign = false;
  EXPECT_EQ(receive_frames(client, 30,
                           [&](const Frame& g, const FrameTime&) {
                             saw_foreign |= g.frame_number == (1 << 30);
                           }),
            30);
  EXPECT_FALSE(saw_foreign);
  EXPECT_EQ(client.stats().foreign_host, 1u);
  EXPECT_EQ(client.stats().decode[DecodeStatus::kTruncated], 2u);
  EXPECT_EQ(client.stats().unexpected_messages, 1u);
}

TEST(NatNetClient, NoServerTimesOut) {
  ServerOptions opt;
  opt.answer_connect = false;
  LoopbackServer server(opt);
  NatNetParams p = test_params(server.command_port());
  p.connect_timeout = 0.3;
  NatNetClient client(p);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(client.connect(), ConnectStatus::kTimeout);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(dt, 0.29);
  EXPECT_LT(dt, 0.6);
  EXPECT_GE(server.connects.load(), 2);  // retried every connect_retry
  EXPECT_FALSE(client.connected());
  auto f = std::make_unique<Frame>();
  FrameTime t;
  EXPECT_EQ(client.poll(milliseconds(50), *f, t), PollStatus::kTimeout);
}

TEST(NatNetClient, LostStreamIsCountedAndReconnects) {
  LoopbackServer server(ServerOptions{});
  NatNetClient client(test_params(server.command_port()));
  ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
  ASSERT_EQ(receive_frames(client, 5, [](const Frame&, const FrameTime&) {}), 5);
  server.pause_stream(true);
  auto f = std::make_unique<Frame>();
  FrameTime t;
  const int connects_before = server.connects.load();
  for (int i = 0; i < 8; ++i) (void)client.poll(milliseconds(100), *f, t);
  EXPECT_EQ(client.stats().streams_lost, 1u);
  EXPECT_GT(server.connects.load(), connects_before);
  server.pause_stream(false);
  EXPECT_EQ(receive_frames(client, 5, [](const Frame&, const FrameTime&) {}), 5);
}

TEST(NatNetClient, BadAddressesThrowAtConstruction) {
  NatNetParams p = test_params();
  p.server_address = "not-an-ip";
  EXPECT_THROW(NatNetClient c(p), std::invalid_argument);
  p = test_params();
  p.local_address = "10.255.255.1";  // not an address of this host: bind fails
  EXPECT_THROW(NatNetClient c(p), std::runtime_error);
}

}  // namespace
}  // namespace dartcatch::test::natnet
