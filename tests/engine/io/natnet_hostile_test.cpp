// Hostile peers against the real NatNetClient (docs/natnet.md "What is accepted"): frames and
// replies from another port of the server's address, unsolicited server infos and responses,
// frame-number jumps whose time stamp disagrees, and a bitstream version change mid-stream.
// The real NatNetServer streams on 127.0.0.1 (natnet_test_util.hpp); the hostile peer is a
// second socket on another loopback port. Every loop is bounded.
// FrameSequence (the number/time-stamp rule) is also checked on its own, without sockets.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "io/natnet/client.hpp"
#include "io/natnet/frame_sequence.hpp"
#include "natnet_test_util.hpp"

namespace dartcatch::test::natnet {
namespace {

using std::chrono::milliseconds;

constexpr std::int32_t kMarkerId = 0x7EADBEEF;  ///< the hostile frames' injected marker

/// A frame following `last` by `frames` in number and `periods` in time stamp (rate_hz), with
/// one injected marker.
std::unique_ptr<Frame> forged_frame(const Frame& last, int frames, double periods,
                                    double rate_hz = 360.0) {
  auto f = std::make_unique<Frame>();
  f->frame_number = last.frame_number + frames;
  f->suffix = last.suffix;
  f->suffix.timestamp = last.suffix.timestamp + periods / rate_hz;
  f->labeled_count = 1;
  f->labeled_markers[0].id = kMarkerId;
  f->labeled_markers[0].position = {9.0f, 9.0f, 9.0f};
  return f;
}

bool has_marker(const Frame& f) {
  for (int i = 0; i < f.labeled_count; ++i) {
    if (f.labeled_markers[static_cast<std::size_t>(i)].id == kMarkerId) return true;
  }
  return false;
}

/// Receives `n` frames; counts those with the injected marker and checks the numbers increase.
struct Reception {
  int frames = 0;
  int forged = 0;
  std::unique_ptr<Frame> last = std::make_unique<Frame>();
};
Reception receive(NatNetClient& client, int n) {
  Reception r;
  std::int32_t previous = std::numeric_limits<std::int32_t>::min();
  r.frames = receive_frames(client, n, [&](const Frame& f, const FrameTime&) {
    r.forged += has_marker(f) ? 1 : 0;
    EXPECT_GT(f.frame_number, previous);
    previous = f.frame_number;
    *r.last = f;
  });
  return r;
}

/// After the hostile input: the next 60 genuine frames arrive; none forged, stale or malformed.
void expect_genuine_frames_accepted(NatNetClient& client) {
  const Reception after = receive(client, 60);
  EXPECT_EQ(after.frames, 60);  // the genuine frames are not made "stale"
  EXPECT_EQ(after.forged, 0);
  EXPECT_EQ(client.stats().stale_frames, 0u);
  EXPECT_EQ(client.stats().decode.failures(), 0u);  // no size_mismatch either
}

/// The loopback server streaming `version` and a client of it (not yet connected).
struct Session {
  ServerOptions opt;
  LoopbackServer server;
  NatNetClient client;
  explicit Session(Version version, Transport transport = Transport::kUnicast)
      : opt(options(version, transport)),
        server(opt),
        client(test_params(server.command_port(), transport, opt.client_data_port)) {}
  static ServerOptions options(Version version, Transport transport) {
    ServerOptions o;
    o.version = version;
    o.multicast = transport == Transport::kMulticast;
    o.client_data_port = o.multicast ? free_udp_port() : 0;
    return o;
  }
};

TEST(NatNetHostile, FrameFromAnotherPortOfTheServerIsDropped) {
  Session s({4, 1, 0, 0});
  NatNetClient& client = s.client;
  ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
  const Reception before = receive(client, 5);
  ASSERT_EQ(before.frames, 5);
  // Frame +999 with a consistent-looking time from 127.0.0.1 on another port, to both sockets.
  UdpPeer hostile;
  const auto bytes = frame_datagram(*forged_frame(*before.last, 999, 1.0), s.opt.version);
  hostile.send_to(client.local_command_port(), bytes);
  hostile.send_to(client.local_data_port(), bytes);
  expect_genuine_frames_accepted(client);
  EXPECT_EQ(client.stats().foreign_port, 2u);
}

TEST(NatNetHostile, UnsolicitedServerInfoAndResponsesChangeNothing) {
  Session s({4, 1, 0, 0});
  NatNetClient& client = s.client;
  LoopbackServer& server = s.server;
  ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
  ASSERT_EQ(receive(client, 5).frames, 5);
  // Baselines: a slow server may have answered a retried NAT_CONNECT twice (the second answer
  // is unsolicited, and arrives before the frames).
  const std::uint64_t infos = client.stats().server_infos;
  const std::uint64_t unsolicited = client.stats().unsolicited_replies;
  // A server info announcing 3.0 from another port, and the same from the server's own
  // command port without a NAT_CONNECT of ours outstanding; a "Bitstream,3.0" response
  // without a request; an echo reply that echoes no request of ours.
  UdpPeer hostile;
  const auto info30 = server_info_datagram({3, 0, 0, 0});
  hostile.send_to(client.local_command_port(), info30);
  server.send_raw(info30);
  std::vector<std::uint8_t> response(64);
  response.resize(encode_response_text("Bitstream,3.0", response));
  hostile.send_to(client.local_command_port(), response);
  server.send_raw(response);
  std::vector<std::uint8_t> echo(64);
  echo.resize(encode_echo_response({12345, 67890}, echo));
  server.send_raw(echo);
  expect_genuine_frames_accepted(client);
  EXPECT_EQ(client.bitstream(), (Version{4, 1, 0, 0}));
  EXPECT_EQ(client.server_info().natnet_version, (Version{4, 1, 0, 0}));
  EXPECT_EQ(client.stats().server_infos, infos);
  EXPECT_EQ(client.stats().foreign_port, 2u);
  EXPECT_EQ(client.stats().unsolicited_replies - unsolicited, 2u);
  EXPECT_GE(client.stats().bad_echo, 1u);  // ours; a genuine reply later than 8 requests too
  EXPECT_FALSE(client.reconnect_needed());
}

TEST(NatNetHostile, FrameNumberJumpWithoutConsistentTimeIsNotBelieved) {
  // From the server's own command port (the only source the client accepts frames from):
  // frame +999 whose time stamp advanced by one period, and frame −50 whose time went forward.
  for (const Transport transport : {Transport::kUnicast, Transport::kMulticast}) {
    SCOPED_TRACE(transport == Transport::kUnicast ? "unicast" : "multicast");
    Session s({3, 0, 0, 0}, transport);
    const ServerOptions& opt = s.opt;
    NatNetClient& client = s.client;
    ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
    const Reception before = receive(client, 10);
    ASSERT_EQ(before.frames, 10);
    EXPECT_NEAR(client.frame_period(), 1.0 / opt.rate_hz, 1e-9);  // measured from the stream
    const auto jump = frame_datagram(*forged_frame(*before.last, 999, 1.0), opt.version);
    const auto back = frame_datagram(*forged_frame(*before.last, -50, 3.0), opt.version);
    if (opt.multicast) {
      // In multicast any port of the server's address may send frames: the time rule stops it.
      UdpPeer hostile;
      hostile.send_to(opt.client_data_port, jump);
      hostile.send_to(opt.client_data_port, back);
    } else {
      s.server.send_raw(jump);
      s.server.send_raw(back);
    }
    expect_genuine_frames_accepted(client);
    EXPECT_EQ(client.stats().inconsistent_frames, 2u);
    EXPECT_EQ(client.stats().frame_restarts, 0u);
  }
}

TEST(NatNetHostile, VersionChangeMidStreamNeedsAFreshConnect) {
  // Multicast 4.1; another client asks the server for "Bitstream,4.0", which in multicast
  // changes the stream for everybody (§3.3). The client refuses to follow on its own: a few
  // undecodable frames, then kReconnectNeeded and the frames dropped undecoded; connect()
  // picks up 4.0.
  Session s({4, 1, 0, 0}, Transport::kMulticast);
  NatNetClient& client = s.client;
  const std::uint16_t server_port = s.server.command_port();
  ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
  ASSERT_EQ(receive(client, 5).frames, 5);
  UdpPeer other;
  std::vector<std::uint8_t> d(512);
  d.resize(encode_connect("other", {0, 0, 0, 0}, d));
  other.send_to(server_port, d);
  d.resize(512);
  d.resize(encode_string_message(MessageId::kRequest, "Bitstream,4.0", d));
  other.send_to(server_port, d);

  auto f = std::make_unique<Frame>();
  FrameTime t;
  bool reported = false;
  for (int i = 0; i < 100 && !reported; ++i) {
    reported = client.poll(milliseconds(20), *f, t) == PollStatus::kReconnectNeeded;
  }
  ASSERT_TRUE(reported);
  EXPECT_TRUE(client.reconnect_needed());
  EXPECT_FALSE(client.connected());
  EXPECT_EQ(client.stats().version_changes, 1u);
  EXPECT_EQ(client.bitstream(), (Version{4, 1, 0, 0}));  // not switched on the fly
  // Later frames are dropped without decoding: no size_mismatch storm.
  const std::uint64_t failures = client.stats().decode.failures();
  EXPECT_LE(failures, 3u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(client.poll(milliseconds(20), *f, t), PollStatus::kReconnectNeeded);
  }
  EXPECT_EQ(client.stats().decode.failures(), failures);
  EXPECT_GT(client.stats().not_connected, 0u);

  ASSERT_EQ(client.connect(), ConnectStatus::kConnected);
  EXPECT_FALSE(client.reconnect_needed());
  EXPECT_EQ(client.bitstream(), (Version{4, 0, 0, 0}));
  EXPECT_EQ(receive(client, 30).frames, 30);
  EXPECT_EQ(client.stats().decode.failures(), failures);
  EXPECT_EQ(client.stats().version_changes, 1u);
}

/// A client fed by hand (handle_datagram) whose NAT_CONNECTs go to a port nobody listens on.
struct HandFed {
  NatNetParams params = [] {
    NatNetParams p = test_params(free_udp_port());
    p.stream_timeout = 0.02;
    p.connect_retry = 0.01;
    return p;
  }();
  NatNetClient client{params};
  std::uint32_t server = htonl(INADDR_LOOPBACK);
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  FrameTime time;
  bool feed(std::span<const std::uint8_t> d, std::int64_t arrival_ns = monotonic_ns()) {
    return client.handle_datagram(d, server, arrival_ns, *frame, time);
  }
};

TEST(NatNetHostile, ResumedSessionWithAnotherVersionIsRefused) {
  HandFed h;
  EXPECT_FALSE(h.feed(server_info_datagram({4, 1, 0, 0})));  // before any NAT_CONNECT
  EXPECT_FALSE(h.client.connected());
  EXPECT_EQ(h.client.stats().unsolicited_replies, 1u);
  h.client.begin_connect();
  EXPECT_FALSE(h.feed(server_info_datagram({4, 1, 0, 0})));
  ASSERT_TRUE(h.client.connected());
  EXPECT_EQ(h.client.bitstream(), (Version{4, 1, 0, 0}));
  EXPECT_FALSE(h.feed(server_info_datagram({3, 0, 0, 0})));  // answered already: unsolicited
  EXPECT_EQ(h.client.stats().unsolicited_replies, 2u);
  EXPECT_EQ(h.client.bitstream(), (Version{4, 1, 0, 0}));
  // The stream is lost: poll() sends NAT_CONNECT again; its answer announces 3.0.
  const std::uint64_t connects = h.client.stats().connects_sent;
  for (int i = 0; i < 50 && h.client.stats().connects_sent == connects; ++i) {
    EXPECT_EQ(h.client.poll(milliseconds(5), *h.frame, h.time), PollStatus::kTimeout);
  }
  ASSERT_GT(h.client.stats().connects_sent, connects);
  EXPECT_FALSE(h.feed(server_info_datagram({3, 0, 0, 0})));
  EXPECT_EQ(h.client.stats().version_changes, 1u);
  EXPECT_TRUE(h.client.reconnect_needed());
  EXPECT_FALSE(h.client.connected());
  EXPECT_EQ(h.client.bitstream(), (Version{4, 1, 0, 0}));
  EXPECT_EQ(h.client.poll(milliseconds(1), *h.frame, h.time), PollStatus::kReconnectNeeded);
  auto f = std::make_unique<Frame>();
  f->frame_number = 7;
  EXPECT_FALSE(h.feed(frame_datagram(*f, {3, 0, 0, 0})));
  EXPECT_EQ(h.client.stats().not_connected, 1u);
  // A fresh connect may choose 3.0.
  h.client.begin_connect();
  EXPECT_FALSE(h.feed(server_info_datagram({3, 0, 0, 0})));
  EXPECT_TRUE(h.client.connected());
  EXPECT_FALSE(h.client.reconnect_needed());
  EXPECT_EQ(h.client.bitstream(), (Version{3, 0, 0, 0}));
  EXPECT_TRUE(h.feed(frame_datagram(*f, {3, 0, 0, 0})));
}

TEST(NatNetHostile, FrameFlaggedBitstreamChangedThatDoesNotDecodeNeedsReconnect) {
  HandFed h;
  h.client.begin_connect();
  EXPECT_FALSE(h.feed(server_info_datagram({4, 1, 0, 0})));
  auto f = std::make_unique<Frame>();
  f->frame_number = 10;
  f->labeled_count = 2;
  ASSERT_TRUE(h.feed(frame_datagram(*f, {4, 1, 0, 0})));
  f->frame_number = 11;
  f->suffix.params = kFrameBitstreamChanged;  // Motive's flag (§6.6), in the 4.0 layout
  EXPECT_FALSE(h.feed(frame_datagram(*f, {4, 0, 0, 0})));
  EXPECT_EQ(h.client.stats().version_changes, 1u);
  EXPECT_TRUE(h.client.reconnect_needed());
  EXPECT_EQ(h.client.stats().decode.failures(), 1u);
}

TEST(NatNetHostile, FramesBeyondTheCapacitiesAreNoVersionChange) {
  HandFed h;
  h.client.begin_connect();
  EXPECT_FALSE(h.feed(server_info_datagram({3, 0, 0, 0})));
  const auto big = hostile_frame(kMaxLabeledMarkers + 1, kMaxLabeledMarkers + 1);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(h.feed(big));
  EXPECT_EQ(h.client.stats().decode[DecodeStatus::kTooManyItems], 5u);
  EXPECT_EQ(h.client.stats().version_changes, 0u);
  EXPECT_TRUE(h.client.connected());
}

// ---- FrameSequence on its own ----------------------------------------------------------------

constexpr double kT = 1.0 / 120.0;  // Motive's default rate
constexpr std::int64_t kTns = 8'333'333;

SequenceInput at(std::int32_t n, double t, std::int64_t arrival_ns) { return {n, t, arrival_ns}; }

/// A sequence that has seen frames 100 and 101 (period measured: 1/120 s).
FrameSequence started() {
  FrameSequence s;
  EXPECT_EQ(s.step(at(100, 100 * kT, 100 * kTns)), SequenceVerdict::kFirst);
  EXPECT_EQ(s.step(at(101, 101 * kT, 101 * kTns)), SequenceVerdict::kNext);
  EXPECT_NEAR(s.period(), kT, 1e-12);
  return s;
}

TEST(NatNetFrameSequence, ConsistentMeansWithinHalfAPeriod) {
  // Property over random gaps and time jitter: accepted iff |Δt − Δn·T| ≤ T/2.
  std::mt19937 rng(14);
  std::uniform_int_distribution<int> gap(-20, 2000);
  std::uniform_real_distribution<double> jitter(-1.5, 1.5);
  for (int k = 0; k < 2000; ++k) {
    FrameSequence s = started();
    const int dn = gap(rng);
    const double err = jitter(rng);                      // in periods
    if (std::abs(std::abs(err) - 0.5) < 1e-6) continue;  // the boundary itself
    const SequenceVerdict v = s.step(at(101 + dn, (101 + dn + err) * kT, 102 * kTns));
    SCOPED_TRACE("dn " + std::to_string(dn) + ", time error " + std::to_string(err) + " T");
    if (std::abs(err) < 0.5) {
      EXPECT_EQ(v, dn >= 1 ? SequenceVerdict::kNext : SequenceVerdict::kStale);
      if (dn >= 1) {
        EXPECT_EQ(s.skipped(), dn - 1);
      }
    } else {
      EXPECT_EQ(v, SequenceVerdict::kInconsistent);
      EXPECT_EQ(s.last_frame_number(), 101);  // not believed: the reference stays
    }
  }
}

TEST(NatNetFrameSequence, BogusJumpDoesNotMakeTheRealFramesStale) {
  FrameSequence s = started();
  EXPECT_EQ(s.step(at(101 + 999, 102 * kT, 102 * kTns)), SequenceVerdict::kInconsistent);
  for (int n = 102; n < 200; ++n) {
    ASSERT_EQ(s.step(at(n, n * kT, n * kTns)), SequenceVerdict::kNext) << n;
  }
  // Bogus frames interleaved with the real ones (each consistent with the previous bogus one)
  // never resync: every real frame clears the chain.
  for (int n = 200; n < 300; ++n) {
    ASSERT_EQ(s.step(at(n + 5000, n * kT + 50.0, n * kTns)), SequenceVerdict::kInconsistent);
    ASSERT_EQ(s.step(at(n, n * kT, n * kTns)), SequenceVerdict::kNext) << n;
  }
  EXPECT_EQ(s.step(at(299, 299 * kT, 300 * kTns)), SequenceVerdict::kStale);  // a duplicate
  EXPECT_EQ(s.step(at(298, 298 * kT, 300 * kTns)), SequenceVerdict::kStale);  // reordered
}

TEST(NatNetFrameSequence, ServerRestartResyncsAfterTwoFrames) {
  FrameSequence s = started();
  for (int n = 102; n < 5000; ++n)
    ASSERT_EQ(s.step(at(n, n * kT, n * kTns)), SequenceVerdict::kNext);
  // Motive restarted (numbers and time from 0, after a pause): consistent with each other, not
  // with the old reference. Two in a row and a gap of ≥ 2 periods: resync.
  const std::int64_t t0 = 6000 * kTns;
  EXPECT_EQ(s.step(at(0, 0.0, t0)), SequenceVerdict::kInconsistent);
  EXPECT_EQ(s.step(at(1, kT, t0 + kTns)), SequenceVerdict::kResync);
  EXPECT_EQ(s.last_frame_number(), 1);
  EXPECT_EQ(s.step(at(2, 2 * kT, t0 + 2 * kTns)), SequenceVerdict::kNext);
  // A take looping without a pause (frame numbers back by 4000, no gap): the chain waits until
  // no real frame came for 2 periods of arrival time.
  FrameSequence loop = started();
  for (int n = 102; n < 5000; ++n) {
    ASSERT_EQ(loop.step(at(n, n * kT, n * kTns)), SequenceVerdict::kNext);
  }
  EXPECT_EQ(loop.step(at(1000, 1000 * kT, 5000 * kTns)), SequenceVerdict::kInconsistent);
  EXPECT_EQ(loop.step(at(1001, 1001 * kT, 5001 * kTns)), SequenceVerdict::kInconsistent);
  EXPECT_EQ(loop.step(at(1002, 1002 * kT, 5002 * kTns)), SequenceVerdict::kResync);
}

TEST(NatNetFrameSequence, RateChangeResyncsAndRemeasures) {
  FrameSequence s = started();
  // 120 → 360 Hz with the numbers running on: a third of a period per frame is inconsistent.
  const double t0 = 101 * kT;
  const std::int64_t a0 = 101 * kTns;
  EXPECT_EQ(s.step(at(102, t0 + kT / 3, a0 + kTns / 3)), SequenceVerdict::kInconsistent);
  EXPECT_EQ(s.step(at(103, t0 + 2 * kT / 3, a0 + 2 * kTns / 3)), SequenceVerdict::kInconsistent);
  SequenceVerdict v = SequenceVerdict::kInconsistent;
  int n = 104;
  for (; n < 110 && v != SequenceVerdict::kResync; ++n) {
    v = s.step(at(n, t0 + (n - 101) * kT / 3, a0 + (n - 101) * kTns / 3));
  }
  ASSERT_EQ(v, SequenceVerdict::kResync);
  EXPECT_NEAR(s.period(), kT / 3, 1e-9);
  EXPECT_EQ(s.step(at(n, t0 + (n - 101) * kT / 3, a0 + (n - 101) * kTns / 3)),
            SequenceVerdict::kNext);
}

TEST(NatNetFrameSequence, UnusableTimeStamps) {
  FrameSequence s = started();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.step(at(102, nan, 102 * kTns)), SequenceVerdict::kInconsistent);
  EXPECT_EQ(s.step(at(103, nan, 103 * kTns)), SequenceVerdict::kInconsistent);  // NaN: no chain
  EXPECT_EQ(s.step(at(104, 104 * kT, 104 * kTns)), SequenceVerdict::kNext);
  // A first pair whose time jumped absurdly far (an hour per frame) teaches no period.
  FrameSequence far;
  EXPECT_EQ(far.step(at(1, 0.0, 0)), SequenceVerdict::kFirst);
  EXPECT_EQ(far.step(at(2, 3600.0, kTns)), SequenceVerdict::kNext);
  EXPECT_EQ(far.period(), 0.0);
  EXPECT_EQ(far.step(at(3, 3600.0 + kT, 2 * kTns)), SequenceVerdict::kNext);
  EXPECT_NEAR(far.period(), kT, 1e-9);
  // A server whose time stamps never advance: the period stays unknown and the numbers alone
  // decide (the rule before time stamps were checked), jumps of ≥ 1000 confirmed by a second.
  FrameSequence z;
  EXPECT_EQ(z.step(at(1, 0.0, 0)), SequenceVerdict::kFirst);
  EXPECT_EQ(z.step(at(2, 0.0, kTns)), SequenceVerdict::kNext);
  EXPECT_EQ(z.step(at(2, 0.0, kTns)), SequenceVerdict::kStale);
  EXPECT_EQ(z.period(), 0.0);
  EXPECT_EQ(z.step(at(5000, 0.0, 2 * kTns)), SequenceVerdict::kInconsistent);
  EXPECT_EQ(z.step(at(5001, 0.0, 3 * kTns)), SequenceVerdict::kResync);
}

}  // namespace
}  // namespace dartcatch::test::natnet
