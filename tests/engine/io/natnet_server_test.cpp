// The simulator's NatNetServer (docs/natnet.md "Server") against the engine's NatNetClient over
// 127.0.0.1, for every bitstream version 3.0, 3.1, 4.0, 4.1: the client decodes exactly what the
// server sent (markers, ids, sizes, residuals, flags, timestamps → latency), camera frames of
// sim::CameraSystem come back in the robot frame; the version asked for in NAT_CONNECT or by
// "Bitstream,M.m"; per-client versions; disconnect and timeout; config refused naming the key.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <memory>
#include <thread>

#include "io/natnet/client.hpp"
#include "io/natnet/server.hpp"
#include "natnet_test_util.hpp"
#include "sim/camera_system.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::test::natnet {
namespace {

using std::chrono::milliseconds;

NatNetServerParams server_params(Version v) {
  NatNetServerParams p = test::shipped_config().natnet_server;
  p.command_port = 0;  // ephemeral
  p.bitstream = v;
  return p;
}

/// Runs the blocking client handshake while this thread keeps the server answering.
ConnectStatus connect(NatNetServer& server, NatNetClient& client) {
  std::atomic<bool> done{false};
  std::thread t([&] {
    while (!done) {
      (void)server.poll_commands(monotonic_ns());
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const ConnectStatus s = client.connect();
  done = true;
  t.join();
  return s;
}

/// Publishes `in` and polls the client until it returns the frame (bounded).
bool deliver(NatNetServer& server, NatNetClient& client, const CameraFrame& in,
             std::int64_t transmit_ns, Frame& out, FrameTime& time) {
  if (server.publish(in, transmit_ns) < 1) return false;
  for (int k = 0; k < 50; ++k) {
    (void)server.poll_commands(monotonic_ns());
    if (client.poll(milliseconds(20), out, time) == PollStatus::kFrame) return true;
  }
  return false;
}

const std::array<Version, 4> kVersions{Version{3, 0, 0, 0}, Version{3, 1, 0, 0},
                                       Version{4, 0, 0, 0}, Version{4, 1, 0, 0}};

TEST(NatNetServer, CameraFramesRoundTripForEveryVersion) {
  const config::Config& cfg = test::shipped_config();
  for (const Version v : kVersions) {
    SCOPED_TRACE("bitstream " + to_string(v));
    NatNetServer server(server_params(v), cfg.natnet.coordinates);
    NatNetParams cp = test_params(server.command_port());
    cp.coordinates = cfg.natnet.coordinates;  // the robot frame comes back
    NatNetClient client(cp);
    ASSERT_EQ(connect(server, client), ConnectStatus::kConnected);
    EXPECT_EQ(client.bitstream(), v);
    EXPECT_EQ(client.server_info().name(), "Motive");
    EXPECT_EQ(client.server_info().clock_frequency, cfg.natnet_server.clock_frequency);
    ASSERT_EQ(server.client_count(), 1);

    sim::CameraSystem cams(cfg.camera, 17);
    const std::array<Vec3, 3> dart{Vec3(0.02, 0.1, 1.6), Vec3(0.02, 0.12, 1.65),
                                   Vec3(0.02, 0.13, 1.7)};
    CameraFrame in, back;
    auto out = std::make_unique<Frame>();
    auto sent = std::make_unique<Frame>();
    FrameTime t;
    for (int k = 0; k < 40; ++k) {
      cams.capture(dart, in);
      in.frame_number += 1;          // NatNet frame numbers start above 0 in Motive
      if (k == 3 && in.count > 0) {  // a marker with id, size and the occluded flag
        RawMarker& m = in.markers[0];
        m.id = (7 << 16) | 3;
        m.size = 0.012;
        m.flags |= dartcatch::kMarkerHasId | dartcatch::kMarkerHasSize | dartcatch::kMarkerOccluded;
      }
      ASSERT_TRUE(deliver(server, client, in, in.arrival_time_ns, *out, t)) << "frame " << k;
      // Exactly what the server sent (the 4.1 precision time only exists from 4.1).
      server.to_natnet_frame(in, in.arrival_time_ns, *sent);
      if (!has_section_sizes(v))
        sent->suffix.precision_seconds = sent->suffix.precision_fraction = 0;
      ASSERT_EQ(frame_difference(*sent, *out), "") << "frame " << k;
      // Timestamps → latency: Transmit − MidExposure = arrival − capture (to a tick).
      ASSERT_TRUE(t.latency.has_system);
      EXPECT_NEAR(t.latency.system,
                  1e-9 * static_cast<double>(in.arrival_time_ns - in.capture_time_ns), 2e-7);
      EXPECT_NEAR(t.latency.software, cfg.natnet_server.software_latency, 2e-7);
      // Back in the robot frame: positions to float precision, residual, flags.
      ASSERT_EQ(io::natnet::to_camera_frame(*out, t, cp.coordinates, back), 0);
      ASSERT_EQ(back.count, in.count);
      EXPECT_EQ(back.frame_number, in.frame_number);
      for (int i = 0; i < in.count; ++i) {
        const RawMarker& a = in.markers[static_cast<std::size_t>(i)];
        const RawMarker& b = back.markers[static_cast<std::size_t>(i)];
        EXPECT_LT((a.position - b.position).norm(), 1e-6) << "frame " << k << " marker " << i;
        EXPECT_NEAR(a.residual, b.residual, 1e-9);
        EXPECT_EQ(b.has(dartcatch::kMarkerOccluded), a.has(dartcatch::kMarkerOccluded));
        EXPECT_EQ(b.id, a.has(dartcatch::kMarkerHasId) ? a.id : i + 1);
        EXPECT_NEAR(b.size,
                    a.has(dartcatch::kMarkerHasSize) ? a.size : cfg.natnet_server.marker_size,
                    1e-9);
      }
    }
    EXPECT_EQ(client.stats().decode.failures(), 0u);
    EXPECT_EQ(client.stats().missed_frames, 0u);
  }
}

TEST(NatNetServer, VersionAskedForByTheClient) {
  for (const Version v : kVersions) {
    SCOPED_TRACE("bitstream " + to_string(v));
    NatNetServer server(server_params({4, 1, 0, 0}));
    NatNetParams cp = test_params(server.command_port());
    cp.bitstream = v;
    NatNetClient client(cp);
    ASSERT_EQ(connect(server, client), ConnectStatus::kConnected);
    EXPECT_EQ(client.bitstream(), v);
    EXPECT_EQ(server.client_version(0), v);
    auto f = std::make_unique<Frame>();
    std::mt19937 rng(5);
    random_frame(rng, v, *f);
    auto out = std::make_unique<Frame>();
    FrameTime t;
    ASSERT_EQ(server.publish(*f), 1);
    bool got = false;
    for (int k = 0; k < 50 && !got; ++k) {
      got = client.poll(milliseconds(20), *out, t) == PollStatus::kFrame;
    }
    ASSERT_TRUE(got);
    EXPECT_EQ(frame_difference(*f, *out), "");
  }
}

TEST(NatNetServer, FixedVersionIsKeptWhenChangesAreNotAllowed) {
  NatNetServerParams p = server_params({3, 1, 0, 0});
  p.allow_bitstream_change = false;
  NatNetServer server(p);
  NatNetParams cp = test_params(server.command_port());
  cp.bitstream = {4, 1, 0, 0};
  NatNetClient client(cp);
  // The client asks, the server answers NAT_UNRECOGNIZED_REQUEST; the client keeps 3.1.
  (void)connect(server, client);
  EXPECT_EQ(server.client_version(0), (Version{3, 1, 0, 0}));
  EXPECT_EQ(client.bitstream(), (Version{3, 1, 0, 0}));
  EXPECT_GE(server.stats().requests, 1u);
}

TEST(NatNetServer, ClientsAreForgottenOnDisconnectAndAfterSilence) {
  NatNetServerParams p = server_params({4, 1, 0, 0});
  p.client_timeout = 0.2;
  NatNetServer server(p);
  {
    NatNetClient client(test_params(server.command_port()));
    ASSERT_EQ(connect(server, client), ConnectStatus::kConnected);
    EXPECT_EQ(server.client_count(), 1);
  }
  // No NAT_DISCONNECT from this client: it is dropped after client_timeout.
  const std::int64_t now = monotonic_ns();
  (void)server.poll_commands(now + 100'000'000);
  EXPECT_EQ(server.client_count(), 1);
  (void)server.poll_commands(now + 300'000'000);
  EXPECT_EQ(server.client_count(), 0);
  EXPECT_EQ(server.stats().clients_timed_out, 1u);
  // A NAT_DISCONNECT from another address than the client's is counted and changes nothing.
  NatNetClient client(test_params(server.command_port()));
  ASSERT_EQ(connect(server, client), ConnectStatus::kConnected);
  ASSERT_EQ(server.client_count(), 1);
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  to.sin_port = htons(server.command_port());
  std::array<std::uint8_t, 16> buf{};
  const std::size_t n = encode_empty(MessageId::kDisconnect, buf);
  // From another socket: not the client, nothing happens.
  (void)::sendto(fd, buf.data(), n, 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
  ::close(fd);
  std::this_thread::sleep_for(milliseconds(20));
  (void)server.poll_commands(monotonic_ns());
  EXPECT_EQ(server.client_count(), 1);
  EXPECT_EQ(server.stats().disconnects, 1u);
}

TEST(NatNetServer, MulticastRoundTrip) {
  NatNetServerParams p = server_params({4, 1, 0, 0});
  p.transport = Transport::kMulticast;
  p.data_port = free_udp_port();
  NatNetServer server(p);
  NatNetClient client(test_params(server.command_port(), Transport::kMulticast, p.data_port));
  ASSERT_EQ(connect(server, client), ConnectStatus::kConnected);
  EXPECT_TRUE(client.server_info().multicast);
  auto f = std::make_unique<Frame>();
  auto out = std::make_unique<Frame>();
  std::mt19937 rng(9);
  random_frame(rng, {4, 1, 0, 0}, *f);
  FrameTime t;
  ASSERT_EQ(server.publish(*f), 1);
  bool got = false;
  for (int k = 0; k < 50 && !got; ++k)
    got = client.poll(milliseconds(20), *out, t) == PollStatus::kFrame;
  ASSERT_TRUE(got);
  EXPECT_EQ(frame_difference(*f, *out), "");
}

TEST(NatNetServer, PublishAndPollDoNotAllocate) {
  NatNetServer server(server_params({4, 1, 0, 0}));
  NatNetClient client(test_params(server.command_port()));
  ASSERT_EQ(connect(server, client), ConnectStatus::kConnected);
  CameraFrame in;
  in.add(RawMarker{});
  test::AllocationScope scope;
  for (int k = 0; k < 100; ++k) {
    in.frame_number = k + 1;
    (void)server.publish(in, 1000 + k);
    (void)server.poll_commands(k);
  }
  EXPECT_EQ(scope.count(), 0u);
}

TEST(NatNetServer, BadConfigurationIsRefusedNamingTheKey) {
  const std::string good = R"(address: 127.0.0.1
command_port: 1510
transport: unicast
multicast_group: 239.255.42.99
data_port: 1511
bitstream: "4.1"
allow_bitstream_change: true
clock_frequency: 10000000
tick_offset: 0.0
software_latency: 0.001
client_timeout: 5.0
marker_size: 0.014
)";
  EXPECT_NO_THROW((void)parse_natnet_server_params(ConfigNode::from_string(good, "s.yaml")));
  auto refused = [&](const std::string& from, const std::string& to, const char* key) {
    std::string y = good;
    y.replace(y.find(from), from.size(), to);
    try {
      (void)parse_natnet_server_params(ConfigNode::from_string(y, "s.yaml"));
      ADD_FAILURE() << key << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  refused("address: 127.0.0.1", "address: localhost", "address");
  refused("bitstream: \"4.1\"", "bitstream: \"2.9\"", "bitstream");
  refused("239.255.42.99", "10.0.0.1", "multicast_group");
  refused("software_latency: 0.001", "software_latency: -0.001", "software_latency");
  refused("clock_frequency: 10000000", "clock_frequency: 0", "clock_frequency");
}

}  // namespace
}  // namespace dartcatch::test::natnet
