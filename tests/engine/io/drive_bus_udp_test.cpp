// The drive bus's UDP backend over real loopback sockets (issue 7, "Drive bus"; issue 14,
// "Drive bus sessions"; docs/drive-bus.md): round trip, foreign hosts and ports, malformed
// datagrams, sequence numbers and their window, sessions, timeout detection, no allocation,
// lockstep with reply_wait against a peer thread; and the simulator's end (session binding,
// takeover after a silence, strangers). Without sockets: drive_bus_test.cpp.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#include "engine/io/drive_bus_test_util.hpp"
#include "io/drive_bus/drive_bus.hpp"
#include "io/drive_bus/udp_drive_bus.hpp"
#include "io/drive_bus/wire.hpp"
#include "io/endpoint.hpp"
#include "sim/cia402_drive.hpp"
#include "sim/elastic_plant.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::io {
namespace {

using namespace bus_test;  // NOLINT(google-build-using-namespace): the tests' samples

/// A bare socket that sends arbitrary bytes from a chosen address.
struct RawPeer {
  UdpSocket socket;
  RawPeer(const char* ip, std::uint16_t port) : socket(parse_ipv4(ip), port, "test") {}
  void send_to(std::uint16_t port, const std::uint8_t* data, std::size_t n) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(port);
    ASSERT_EQ(::sendto(socket.fd(), data, n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)),
              static_cast<ssize_t>(n));
  }
  void send_feedback(std::uint16_t port, std::uint32_t seq, const TxArray& tx,
                     std::uint64_t session) const {
    std::uint8_t buf[kFeedbackSize];
    ASSERT_EQ(encode_feedback(header(seq, 0, seq, session), tx, buf), kFeedbackSize);
    send_to(port, buf, sizeof(buf));
  }
  void send_command(std::uint16_t port, std::uint32_t seq, const RxArray& rx,
                    std::uint64_t session) const {
    std::uint8_t buf[kCommandSize];
    ASSERT_EQ(encode_command(header(seq, 0, seq, session), rx, buf), kCommandSize);
    send_to(port, buf, sizeof(buf));
  }
  /// True if a datagram is waiting on this socket (drained).
  [[nodiscard]] bool got_something() const {
    std::uint8_t buf[512];
    return ::recv(socket.fd(), buf, sizeof(buf), MSG_DONTWAIT) >= 0;
  }
};

DriveBusParams loopback_params(std::uint16_t peer_port) {
  DriveBusParams p = test::shipped_config().drive_bus;
  p.backend = DriveBusBackend::kUdp;
  p.peer_host = p.local_host = "127.0.0.1";
  p.peer_port = peer_port;
  p.local_port = 0;
  p.reply_wait = 0.0;
  return p;
}

/// Exchanges until feedback arrives (the datagram needs a moment on a loaded machine).
BusStatus exchange_until_data(UdpDriveBus& bus, const RxArray& rx, TxArray& tx) {
  BusStatus s = BusStatus::kTimeout;
  for (int i = 0; i < 2000; ++i) {
    s = bus.exchange(rx, tx);
    if (s == BusStatus::kOk) return s;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return s;
}

TEST(UdpDriveBus, RoundTripOverLoopback) {
  UdpDrivePeer peer(loopback_params(0), 0);  // ephemeral port
  UdpDriveBus bus(loopback_params(peer.port()));
  TxArray tx{};
  EXPECT_EQ(bus.exchange(sample_rx(1), tx), BusStatus::kTimeout) << "nothing received yet";
  RxArray rx{};
  ASSERT_TRUE(peer.receive(rx, 1.0));
  EXPECT_TRUE(same(rx, sample_rx(1)));
  EXPECT_EQ(peer.last_header().sequence, 1u);
  EXPECT_EQ(peer.last_header().cycle, 1u);
  ASSERT_TRUE(peer.has_engine());
  ASSERT_TRUE(peer.send(sample_tx(1), 42));
  ASSERT_EQ(exchange_until_data(bus, sample_rx(2), tx), BusStatus::kOk);
  EXPECT_TRUE(same(tx, sample_tx(1)));
  EXPECT_EQ(bus.last_header().ack, 1u) << "the feedback answers command 1";
  EXPECT_EQ(bus.last_header().cycle, 42u);
  EXPECT_EQ(bus.stats().foreign_host, 0u);
  EXPECT_EQ(bus.stats().malformed, 0u);
  EXPECT_EQ(peer.stats().accepted, 1u);
}

TEST(UdpDriveBus, IgnoresOtherHostsAndPorts) {
  RawPeer peer("127.0.0.1", 0);
  UdpDriveBus bus(loopback_params(peer.socket.port()));
  RawPeer other_port("127.0.0.1", 0);
  RawPeer other_host("127.0.0.2", 0);  // all of 127/8 is loopback on Linux
  other_port.send_feedback(bus.local_port(), 1, sample_tx(1), bus.session());
  other_host.send_feedback(bus.local_port(), 1, sample_tx(1), bus.session());
  TxArray tx{};
  for (int i = 0; i < 200 && bus.stats().foreign_host < 2; ++i) {
    EXPECT_NE(bus.exchange(sample_rx(0), tx), BusStatus::kOk);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_EQ(bus.stats().foreign_host, 2u);
  EXPECT_EQ(bus.stats().accepted, 0u);
  EXPECT_TRUE(same(tx, TxArray{}));
  peer.send_feedback(bus.local_port(), 1, sample_tx(3), bus.session());
  EXPECT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  EXPECT_TRUE(same(tx, sample_tx(3)));

  // The simulator's end checks the engine's address (and port when it is configured).
  DriveBusParams pp = loopback_params(0);
  pp.local_port = other_port.socket.port();
  UdpDrivePeer sim_end(pp, 0);
  std::uint8_t cmd[kCommandSize];
  ASSERT_EQ(encode_command(header(1, 0, 1), sample_rx(0), cmd), kCommandSize);
  other_host.send_to(sim_end.port(), cmd, sizeof(cmd));
  peer.send_to(sim_end.port(), cmd, sizeof(cmd));  // right host, wrong port
  other_port.send_to(sim_end.port(), cmd, sizeof(cmd));
  RxArray rx{};
  bool got = false;
  for (int i = 0; i < 200 && !got; ++i) got = sim_end.receive(rx, 0.01);
  EXPECT_TRUE(got);
  for (int i = 0; i < 20 && sim_end.stats().foreign_host < 2; ++i) (void)sim_end.receive(rx, 0.01);
  EXPECT_EQ(sim_end.stats().foreign_host, 2u);
  EXPECT_EQ(sim_end.stats().accepted, 1u);
}

TEST(UdpDriveBus, CountsAndDropsMalformedDatagrams) {
  RawPeer peer("127.0.0.1", 0);
  UdpDriveBus bus(loopback_params(peer.socket.port()));
  std::uint8_t good[kFeedbackSize];
  ASSERT_EQ(encode_feedback(header(1, 0, 1, bus.session()), sample_tx(1), good), kFeedbackSize);
  std::vector<std::uint8_t> big(4000, 0xAB);
  std::memcpy(big.data(), good, kFeedbackSize);
  peer.send_to(bus.local_port(), good, 10);                 // truncated
  peer.send_to(bus.local_port(), good, kFeedbackSize - 1);  // one byte short
  peer.send_to(bus.local_port(), big.data(), big.size());   // oversized
  std::uint8_t cmd[kCommandSize];
  ASSERT_EQ(encode_command(header(1, 0, 1, bus.session()), sample_rx(1), cmd), kCommandSize);
  peer.send_to(bus.local_port(), cmd, sizeof(cmd));  // a command, not feedback
  peer.send_to(bus.local_port(), good, 0);           // empty
  TxArray tx{};
  for (int i = 0; i < 400 && bus.stats().malformed < 5; ++i) {
    EXPECT_NE(bus.exchange(sample_rx(0), tx), BusStatus::kOk);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_EQ(bus.stats().malformed, 5u);
  EXPECT_EQ(bus.stats().accepted, 0u);
  EXPECT_TRUE(same(tx, TxArray{}));
}

TEST(UdpDriveBus, SequenceNumbersDropOldAndCountGaps) {
  RawPeer peer("127.0.0.1", 0);
  UdpDriveBus bus(loopback_params(peer.socket.port()));
  TxArray tx{};
  peer.send_feedback(bus.local_port(), 5, sample_tx(5), bus.session());
  ASSERT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  EXPECT_TRUE(same(tx, sample_tx(5)));
  peer.send_feedback(bus.local_port(), 3, sample_tx(3), bus.session());  // older
  peer.send_feedback(bus.local_port(), 5, sample_tx(4), bus.session());  // duplicate number
  for (int i = 0; i < 400 && bus.stats().old_sequence < 2; ++i) {
    EXPECT_NE(bus.exchange(sample_rx(0), tx), BusStatus::kOk);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_EQ(bus.stats().old_sequence, 2u);
  EXPECT_TRUE(same(tx, sample_tx(5))) << "old data must not replace newer";
  peer.send_feedback(bus.local_port(), 9, sample_tx(9), bus.session());  // 6, 7, 8 lost
  peer.send_feedback(bus.local_port(), 10, sample_tx(10),
                     bus.session());  // both may arrive in one cycle
  for (int i = 0; i < 400 && bus.last_header().sequence != 10; ++i) {
    (void)bus.exchange(sample_rx(0), tx);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_TRUE(same(tx, sample_tx(10)));
  EXPECT_EQ(bus.stats().sequence_gaps, 3u);
}

TEST(UdpDriveBus, DetectsTheTimeout) {
  RawPeer peer("127.0.0.1", 0);
  DriveBusParams p = loopback_params(peer.socket.port());
  p.timeout_cycles = 5;
  UdpDriveBus bus(p);
  TxArray tx{};
  peer.send_feedback(bus.local_port(), 1, sample_tx(1), bus.session());
  ASSERT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  for (int k = 1; k < p.timeout_cycles; ++k) {
    EXPECT_EQ(bus.exchange(sample_rx(0), tx), BusStatus::kStale) << k;
    EXPECT_TRUE(same(tx, sample_tx(1))) << "the last feedback is held";
  }
  EXPECT_EQ(bus.exchange(sample_rx(0), tx), BusStatus::kTimeout);
  EXPECT_EQ(bus.exchange(sample_rx(0), tx), BusStatus::kTimeout);
  EXPECT_EQ(bus.stats().timeouts, 1u);
  EXPECT_EQ(bus.stats().missing, static_cast<std::uint64_t>(p.timeout_cycles + 1));
  peer.send_feedback(bus.local_port(), 2, sample_tx(2), bus.session());
  EXPECT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk) << "recovers";
}

TEST(UdpDriveBus, OpensARandomSessionAndDropsFeedbackOfAnother) {
  RawPeer peer("127.0.0.1", 0);
  UdpDriveBus bus(loopback_params(peer.socket.port()));
  UdpDriveBus other(loopback_params(peer.socket.port()));
  EXPECT_NE(bus.session(), 0u);
  EXPECT_NE(bus.session(), other.session()) << "64 random bits";
  EXPECT_EQ(bus.stats().sessions, 1u);
  TxArray tx{};
  // From the peer's own address and port, numbered higher, but for an earlier engine's session.
  peer.send_feedback(bus.local_port(), 100, sample_tx(100), bus.session() ^ 1u);
  for (int i = 0; i < 400 && bus.stats().foreign_session < 1; ++i) {
    EXPECT_NE(bus.exchange(sample_rx(0), tx), BusStatus::kOk);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_EQ(bus.stats().foreign_session, 1u);
  EXPECT_TRUE(same(tx, TxArray{}));
  peer.send_feedback(bus.local_port(), 1, sample_tx(1), bus.session());
  ASSERT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  EXPECT_TRUE(same(tx, sample_tx(1)));
  EXPECT_EQ(bus.stats().old_sequence, 0u);
}

TEST(UdpDriveBus, DropsASequenceJumpAndKeepsAcceptingItsPeer) {
  RawPeer peer("127.0.0.1", 0);
  UdpDriveBus bus(loopback_params(peer.socket.port()));
  TxArray tx{};
  peer.send_feedback(bus.local_port(), 5, sample_tx(5), bus.session());
  ASSERT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  peer.send_feedback(bus.local_port(), 5 + 0x7FFFFFFFu, sample_tx(99), bus.session());
  for (int i = 0; i < 400 && bus.stats().sequence_jumps < 1; ++i) {
    EXPECT_NE(bus.exchange(sample_rx(0), tx), BusStatus::kOk);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_EQ(bus.stats().sequence_jumps, 1u);
  EXPECT_TRUE(same(tx, sample_tx(5))) << "the jump is not believed";
  peer.send_feedback(bus.local_port(), 6, sample_tx(6), bus.session());
  ASSERT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  EXPECT_TRUE(same(tx, sample_tx(6))) << "later genuine feedback is not 'old'";
  EXPECT_EQ(bus.stats().old_sequence, 0u);
  EXPECT_EQ(bus.stats().sequence_gaps, 0u);
}

TEST(UdpDriveBus, AfterATimeoutTheNextFeedbackIsTheNewReference) {
  // A peer that lost more than sequence_window datagrams (this end stalled, its socket buffer
  // overflowed) is heard again once the bus has timed out.
  RawPeer peer("127.0.0.1", 0);
  DriveBusParams p = loopback_params(peer.socket.port());
  p.timeout_cycles = 3;
  UdpDriveBus bus(p);
  TxArray tx{};
  peer.send_feedback(bus.local_port(), 1, sample_tx(1), bus.session());
  ASSERT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  const std::uint32_t far = 2 + p.sequence_window;
  peer.send_feedback(bus.local_port(), far, sample_tx(2), bus.session());
  for (int i = 0; i < 400 && bus.stats().sequence_jumps < 1; ++i) {
    (void)bus.exchange(sample_rx(0), tx);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_EQ(bus.stats().sequence_jumps, 1u);
  while (bus.exchange(sample_rx(0), tx) != BusStatus::kTimeout) {
  }
  peer.send_feedback(bus.local_port(), far + 1, sample_tx(3), bus.session());
  ASSERT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  EXPECT_TRUE(same(tx, sample_tx(3)));
  EXPECT_EQ(bus.stats().resyncs, 1u);
  peer.send_feedback(bus.local_port(), far + 2, sample_tx(4), bus.session());
  ASSERT_EQ(exchange_until_data(bus, sample_rx(0), tx), BusStatus::kOk);
  EXPECT_TRUE(same(tx, sample_tx(4)));
}

// --- the simulator's end: sessions ----------------------------------------------------------

constexpr std::int64_t kCycleNs = 125000;  // T_s = 125 µs, the peer's injected clock per cycle

/// Waits for a datagram at the peer (bounded), then receives at the injected time `t_ns`.
bool peer_receive(UdpDrivePeer& peer, RxArray& rx, std::int64_t t_ns, double wait_s = 1.0) {
  (void)peer.wait(wait_s);
  return peer.receive_at(rx, t_ns);
}

TEST(UdpDrivePeer, AStrangersDatagramChangesNothing) {
  // As dartcatch-sim --engine-port 0: any port of the engine host may open the session.
  DriveBusParams p = loopback_params(0);
  UdpDrivePeer peer(p, 0);
  UdpDriveBus bus(loopback_params(peer.port()));
  RawPeer stranger("127.0.0.1", 0);
  TxArray tx{};
  RxArray rx{};
  (void)bus.exchange(sample_rx(1), tx);
  ASSERT_TRUE(peer_receive(peer, rx, 0, 1.0));
  ASSERT_EQ(peer.session(), bus.session());
  EXPECT_EQ(peer.engine_port(), bus.local_port());
  // Higher sequence numbers from another port: with the session's id, and with another id.
  stranger.send_command(peer.port(), 1000, sample_rx(7), bus.session());
  stranger.send_command(peer.port(), 2000, sample_rx(8), bus.session() + 1);
  ASSERT_TRUE(peer.wait(1.0));
  EXPECT_FALSE(peer.receive_at(rx, kCycleNs)) << "nothing new for the session";
  for (int i = 0; i < 100 && peer.stats().foreign_session < 2; ++i) {
    (void)peer_receive(peer, rx, kCycleNs, 0.01);
  }
  EXPECT_EQ(peer.stats().foreign_session, 2u);
  EXPECT_TRUE(same(rx, sample_rx(1)));
  EXPECT_EQ(peer.engine_port(), bus.local_port()) << "still answering the session's sender";
  ASSERT_TRUE(peer.send(sample_tx(1), 1));
  ASSERT_EQ(exchange_until_data(bus, sample_rx(2), tx), BusStatus::kOk);
  EXPECT_TRUE(same(tx, sample_tx(1)));
  EXPECT_FALSE(stranger.got_something()) << "the stranger gets no reply";
  // The session's next command is accepted: the strangers' numbers did not make it "old".
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) got = peer_receive(peer, rx, 2 * kCycleNs, 0.01);
  EXPECT_TRUE(got);
  EXPECT_TRUE(same(rx, sample_rx(2)));
  EXPECT_EQ(peer.stats().old_sequence, 0u);
  EXPECT_EQ(peer.stats().sequence_jumps, 0u);
  EXPECT_EQ(peer.stats().sessions, 1u);
}

TEST(UdpDrivePeer, DropsASequenceJumpOfTheSessionAndKeepsAcceptingIt) {
  UdpDrivePeer peer(loopback_params(0), 0);
  RawPeer engine("127.0.0.1", 0);
  const std::uint64_t session = 0xC0FFEEull;
  RxArray rx{};
  engine.send_command(peer.port(), 1, sample_rx(1), session);
  ASSERT_TRUE(peer_receive(peer, rx, 0));
  engine.send_command(peer.port(), 1 + 0x7FFFFFFFu, sample_rx(9), session);  // +2^31 - 1
  ASSERT_TRUE(peer.wait(1.0));
  EXPECT_FALSE(peer.receive_at(rx, kCycleNs));
  EXPECT_EQ(peer.stats().sequence_jumps, 1u);
  EXPECT_TRUE(same(rx, sample_rx(1)));
  for (std::uint32_t k = 2; k <= 4; ++k) {
    engine.send_command(peer.port(), k, sample_rx(static_cast<int>(k)), session);
    ASSERT_TRUE(peer_receive(peer, rx, k * kCycleNs)) << "genuine command " << k;
    EXPECT_TRUE(same(rx, sample_rx(static_cast<int>(k))));
  }
  EXPECT_EQ(peer.stats().old_sequence, 0u);
  EXPECT_EQ(peer.stats().sequence_gaps, 0u);
}

TEST(UdpDrivePeer, TheSameSessionBackAfterItsSilenceIsHeardAgain) {
  // A jump is dropped while the session is live; after session_timeout without an accepted
  // command the session's next command is the new reference (no lock-out for good).
  const DriveBusParams p = loopback_params(0);
  UdpDrivePeer peer(p, 0);
  RawPeer engine("127.0.0.1", 0);
  RxArray rx{};
  engine.send_command(peer.port(), 1, sample_rx(1), 77);
  ASSERT_TRUE(peer_receive(peer, rx, 0));
  const std::uint32_t far = 2 + p.sequence_window;
  engine.send_command(peer.port(), far, sample_rx(2), 77);
  ASSERT_TRUE(peer.wait(1.0));
  EXPECT_FALSE(peer.receive_at(rx, kCycleNs));
  const auto timeout_ns = static_cast<std::int64_t>(std::llround(p.session_timeout * 1e9));
  engine.send_command(peer.port(), far + 1, sample_rx(3), 77);
  ASSERT_TRUE(peer_receive(peer, rx, timeout_ns));
  EXPECT_TRUE(same(rx, sample_rx(3)));
  EXPECT_EQ(peer.stats().sequence_jumps, 1u);
  EXPECT_EQ(peer.stats().resyncs, 1u);
  EXPECT_EQ(peer.stats().sessions, 1u) << "the same session, not a takeover";
}

/// One cycle of the engine restart test: the bus sends, the peer receives at t = cycle·T_s and
/// answers, and the bus's socket has the answer before its next exchange.
struct RestartRig {
  UdpDrivePeer peer{loopback_params(0), 0};
  std::int64_t cycle = 0;
  RxArray rx{};

  /// Returns the bus's status of this cycle and whether the peer accepted its command.
  std::pair<BusStatus, bool> step(UdpDriveBus& bus, int k) {
    TxArray tx{};
    const BusStatus s = bus.exchange(sample_rx(k), tx);
    const bool got = peer_receive(peer, rx, cycle * kCycleNs);
    if (got) {
      EXPECT_TRUE(peer.send(sample_tx(k), static_cast<std::uint64_t>(cycle)));
      EXPECT_TRUE(bus.wait(1.0));
    }
    ++cycle;
    return {s, got};
  }
};

TEST(UdpDrivePeer, AnEngineRestartedAfterTheSessionTimeoutIsAnsweredInTheNextCycle) {
  // The engine side restarts (a new UdpDriveBus: new session, sequence from 1), once on a new
  // port and once on the old one. Exact expectation, with the peer's clock injected (cycle c at
  // c·125 µs): the old session's last command is accepted at cycle c0; every command of the new
  // session before c0 + session_timeout/T_s (= c0 + 400) is dropped and counted as a foreign
  // session; the command of cycle c0 + 400 binds the new session, and the new bus's exchange of
  // the next cycle returns kOk: one cycle after the timeout (the issue allows 10).
  for (const bool same_port : {false, true}) {
    SCOPED_TRACE(same_port ? "restarted on the same port" : "restarted on a new port");
    RestartRig rig;
    const DriveBusParams p = loopback_params(rig.peer.port());
    const std::int64_t timeout_cycles =
        std::llround(p.session_timeout * 1e9) / kCycleNs;  // 400 with the shipped 0.05 s
    auto bus = std::make_unique<UdpDriveBus>(p);
    const std::uint16_t old_port = bus->local_port();
    const std::uint64_t old_session = bus->session();
    for (int k = 0; k < 20; ++k) ASSERT_TRUE(rig.step(*bus, k).second) << k;
    const std::int64_t c0 = rig.cycle - 1;
    bus.reset();

    DriveBusParams p2 = p;
    if (same_port) p2.local_port = old_port;
    bus = std::make_unique<UdpDriveBus>(p2);
    ASSERT_NE(bus->session(), old_session);
    std::int64_t bound_at = -1;
    std::int64_t answered_at = -1;
    for (int k = 0; k < 1000 && answered_at < 0; ++k) {
      const auto [status, accepted] = rig.step(*bus, k);
      if (status == BusStatus::kOk) answered_at = rig.cycle - 1;
      if (accepted && bound_at < 0) bound_at = rig.cycle - 1;
    }
    EXPECT_EQ(bound_at, c0 + timeout_cycles) << "the new session binds when the old timed out";
    EXPECT_EQ(answered_at, c0 + timeout_cycles + 1) << "and is answered in the next cycle";
    EXPECT_EQ(rig.peer.stats().foreign_session, static_cast<std::uint64_t>(timeout_cycles - 1));
    EXPECT_EQ(rig.peer.stats().sessions, 2u);
    EXPECT_EQ(rig.peer.session(), bus->session());
    EXPECT_EQ(rig.peer.engine_port(), bus->local_port());
    EXPECT_EQ(rig.peer.stats().old_sequence, 0u);
    // The new session goes on; the peer numbers its feedback afresh: replies 1 (at the binding)
    // and 2 (answering the cycle after it) are in, reply 3 answers this step.
    ASSERT_TRUE(rig.step(*bus, 0).second);
    TxArray tx{};
    EXPECT_EQ(bus->exchange(sample_rx(0), tx), BusStatus::kOk);
    EXPECT_EQ(bus->last_header().sequence, 3u);
    EXPECT_EQ(bus->stats().foreign_session, 0u);
  }
}

TEST(UdpDriveBus, ExchangeAllocatesNothing) {
  UdpDrivePeer peer(loopback_params(0), 0);
  UdpDriveBus bus(loopback_params(peer.port()));
  TxArray tx{};
  RxArray rx{};
  (void)bus.exchange(sample_rx(0), tx);
  test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    (void)bus.exchange(sample_rx(k), tx);
    (void)peer.receive(rx, 0.0);
    (void)peer.send(sample_tx(k), static_cast<std::uint64_t>(k));
  }
  EXPECT_EQ(scope.count(), 0u);
}

/// The simulator's loop in "driven" mode: every command is answered with the feedback latched
/// before the drives apply it, then the drives and the plant advance one cycle.
struct PeerThread {
  const config::Config& cfg = test::shipped_config();
  sim::ElasticPlant plant{cfg.robot, cfg.simulator};
  sim::DriveSet drives{cfg.drives, 1.0 / cfg.controller.sample_time, cfg.simulator.plant_rate};
  UdpDrivePeer peer{loopback_params(0), 0};
  std::atomic<bool> stop{false};
  std::thread thread;

  PeerThread() {
    plant.reset(Pose::Zero());
    plant.set_brakes(0x3F);
    drives.reset(plant);
    thread = std::thread([this] {
      RxArray rx{};
      while (!stop.load()) {
        if (!peer.receive(rx, 0.01)) continue;
        drives.write(rx);
        (void)peer.send(drives.read(), static_cast<std::uint64_t>(drives.cycles()));
        std::uint8_t brakes = 0;
        for (int i = 0; i < cia402::kAxes; ++i) {
          if (drives.drive(i).state() != cia402::State::kOperationEnabled) brakes |= 1u << i;
        }
        plant.set_brakes(brakes);
        drives.advance(plant);
      }
    });
  }
  ~PeerThread() {
    stop = true;
    thread.join();
  }
};

TEST(UdpDriveBus, LockstepWithReplyWaitEnablesTheDrives) {
  PeerThread sim;
  DriveBusParams p = loopback_params(sim.peer.port());
  p.reply_wait = 0.5;
  UdpDriveBus bus(p);
  RxArray rx{};
  TxArray tx{};
  const auto all = [&](std::uint16_t cw, double torque) {
    for (auto& r : rx) r = {cw, cia402::kModeCyclicSyncTorque, torque};
  };
  const auto state = [&](int i) {
    return cia402::state_of(tx[static_cast<std::size_t>(i)].statusword);
  };
  all(cia402::kDisableVoltage, 0.0);
  int k = 0;
  for (; k < 2000 && state(0) != cia402::State::kSwitchOnDisabled; ++k) {
    ASSERT_EQ(bus.exchange(rx, tx), BusStatus::kOk) << "cycle " << k;
  }
  for (const std::uint16_t cw : {cia402::kShutdown, cia402::kSwitchOn, cia402::kEnableOperation}) {
    all(cw, -1.0);
    ASSERT_EQ(bus.exchange(rx, tx), BusStatus::kOk);  // feedback before this command
    ASSERT_EQ(bus.exchange(rx, tx), BusStatus::kOk);  // after it
    EXPECT_EQ(bus.last_header().ack, bus.stats().sent) << "each reply answers its command";
  }
  for (int c = 0; c < 40; ++c) ASSERT_EQ(bus.exchange(rx, tx), BusStatus::kOk);
  for (int i = 0; i < cia402::kAxes; ++i) {
    EXPECT_EQ(state(i), cia402::State::kOperationEnabled) << "axis " << i;
    EXPECT_NEAR(tx[static_cast<std::size_t>(i)].torque, -1.0, 1e-6);
  }
  EXPECT_EQ(bus.stats().missing, 0u);
  EXPECT_EQ(bus.stats().sequence_gaps, 0u);
}

}  // namespace
}  // namespace dartcatch::io
