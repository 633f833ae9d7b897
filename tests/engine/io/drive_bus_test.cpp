// The drive bus (issue 7, "Drive bus"; issue 14, "Drive bus sessions"; docs/drive-bus.md): the
// wire codec and a fuzz-ish property over random bytes, the UDP backend over real loopback
// sockets (round trip, foreign hosts and ports, malformed datagrams, sequence numbers and their
// window, sessions, timeout detection, lockstep with reply_wait against a peer thread), the
// simulator's end (session binding, takeover after a silence, strangers), the in-process
// backend, and the bus parameters.

#include "io/drive_bus/drive_bus.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <rapidcheck/gtest.h>
#include <sys/socket.h>

#include <atomic>
#include <cstring>
#include <limits>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#include "io/drive_bus/udp_drive_bus.hpp"
#include "io/drive_bus/wire.hpp"
#include "sim/cia402_drive.hpp"
#include "sim/elastic_plant.hpp"
#include "sim/in_process_drive_bus.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::io {
namespace {

using cia402::RxArray;
using cia402::TxArray;

RxArray sample_rx(int k) {
  RxArray rx{};
  for (int i = 0; i < cia402::kAxes; ++i) {
    rx[static_cast<std::size_t>(i)] = {static_cast<std::uint16_t>(0x000F + 16 * i),
                                       static_cast<std::int8_t>(10 - i), -1.25 * i + 0.001 * k};
  }
  return rx;
}

TxArray sample_tx(int k) {
  TxArray tx{};
  for (int i = 0; i < cia402::kAxes; ++i) {
    tx[static_cast<std::size_t>(i)] = {static_cast<std::uint16_t>(0x0237 + i),
                                       10,
                                       -100000 * i + k,
                                       0.5 * i - 3.0,
                                       0.01 * k - i,
                                       static_cast<std::uint16_t>(i == 3 ? 0x8311 : 0)};
  }
  return tx;
}

bool same(const RxArray& a, const RxArray& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].controlword != b[i].controlword || a[i].mode != b[i].mode ||
        a[i].target_torque != b[i].target_torque) {
      return false;
    }
  }
  return true;
}

bool same(const TxArray& a, const TxArray& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].statusword != b[i].statusword || a[i].mode_display != b[i].mode_display ||
        a[i].position != b[i].position || a[i].velocity != b[i].velocity ||
        a[i].torque != b[i].torque || a[i].error_code != b[i].error_code) {
      return false;
    }
  }
  return true;
}

BusHeader header(std::uint32_t sequence, std::uint32_t ack, std::uint64_t cycle,
                 std::uint64_t session = 0x0123456789ABCDEFull) {
  BusHeader h;
  h.session = session;
  h.sequence = sequence;
  h.ack = ack;
  h.cycle = cycle;
  return h;
}

TEST(DriveBusWire, RoundTripsAndHasTheDocumentedSizes) {
  std::uint8_t buf[256];
  ASSERT_EQ(encode_command(header(7, 3, 123456789012ull), sample_rx(1), buf), 104u);
  BusHeader h;
  RxArray rx{};
  ASSERT_EQ(decode_command({buf, 104}, h, rx), WireStatus::kOk);
  EXPECT_EQ(h.kind, BusKind::kCommand);
  EXPECT_EQ(h.session, 0x0123456789ABCDEFull);
  EXPECT_EQ(h.sequence, 7u);
  EXPECT_EQ(h.ack, 3u);
  EXPECT_EQ(h.cycle, 123456789012ull);
  EXPECT_TRUE(same(rx, sample_rx(1)));
  // Little endian, magic first: bytes 'D' 'C' 'D' 'B', then version 2.
  EXPECT_EQ(std::memcmp(buf, "DCDB", 4), 0);
  EXPECT_EQ(buf[4], 2);
  EXPECT_EQ(buf[5], 0);
  EXPECT_EQ(buf[6], 1);     // kind: command
  EXPECT_EQ(buf[7], 6);     // axes
  EXPECT_EQ(buf[8], 0xEF);  // session, low byte first
  EXPECT_EQ(buf[15], 0x01);
  EXPECT_EQ(buf[16], 7);     // sequence
  EXPECT_EQ(buf[20], 3);     // ack
  EXPECT_EQ(buf[24], 0x14);  // cycle 123456789012 = 0x1CBE991A14

  ASSERT_EQ(encode_feedback(header(9, 7, 5), sample_tx(2), buf), 200u);
  TxArray tx{};
  ASSERT_EQ(decode_feedback({buf, 200}, h, tx), WireStatus::kOk);
  EXPECT_EQ(h.kind, BusKind::kFeedback);
  EXPECT_EQ(h.session, 0x0123456789ABCDEFull);
  EXPECT_TRUE(same(tx, sample_tx(2)));
  // A feedback is not a command and vice versa.
  EXPECT_EQ(decode_command({buf, 200}, h, rx), WireStatus::kWrongSize);
  EXPECT_EQ(encode_command(header(1, 0, 0), rx, {buf, 103}), 0u) << "buffer too small";
}

TEST(DriveBusWire, RejectsMalformedDatagramsWithoutTouchingTheOutputs) {
  std::uint8_t good[kCommandSize];
  ASSERT_EQ(encode_command(header(1, 0, 0), sample_rx(0), good), kCommandSize);
  const RxArray before = sample_rx(5);
  const auto check = [&](std::vector<std::uint8_t> d, WireStatus expected, const char* what) {
    BusHeader h;
    h.sequence = 77;
    RxArray rx = before;
    EXPECT_EQ(decode_command(d, h, rx), expected) << what;
    EXPECT_TRUE(same(rx, before)) << what;
    EXPECT_EQ(h.sequence, 77u) << what;
  };
  const std::vector<std::uint8_t> base(good, good + kCommandSize);
  for (std::size_t n = 0; n < kCommandSize; ++n) {
    check({base.begin(), base.begin() + static_cast<long>(n)}, WireStatus::kWrongSize, "truncated");
  }
  std::vector<std::uint8_t> d = base;
  d.push_back(0);
  check(d, WireStatus::kWrongSize, "one byte too many");
  d = base;
  d[0] ^= 1;
  check(d, WireStatus::kBadMagic, "magic");
  d = base;
  d[4] = 1;
  check(d, WireStatus::kBadVersion, "version 1 (no session)");
  d = base;
  d[4] = 3;
  check(d, WireStatus::kBadVersion, "version 3");
  d = base;
  d[6] = 2;
  check(d, WireStatus::kBadKind, "kind");
  d = base;
  d[7] = 5;
  check(d, WireStatus::kBadAxisCount, "axes");
  d = base;
  std::memset(&d[8], 0, 8);
  check(d, WireStatus::kBadValue, "session 0");
  d = base;
  d[kBusHeaderSize + 12 * 2 + 3] = 1;
  check(d, WireStatus::kBadValue, "reserved byte");
  d = base;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&d[kBusHeaderSize + 12 * 4 + 4], &nan, 8);
  check(d, WireStatus::kBadValue, "NaN torque");
  d = base;
  const double inf = std::numeric_limits<double>::infinity();
  std::memcpy(&d[kBusHeaderSize + 4], &inf, 8);
  check(d, WireStatus::kBadValue, "infinite torque");
}

RC_GTEST_PROP(DriveBusWire, RandomBytesNeverCrashAndOkMeansCanonical,
              (std::vector<std::uint8_t> bytes, bool as_feedback, bool with_header)) {
  // Half of the cases get a valid header and the right size, so that the PDO checks run too.
  if (with_header) {
    const std::size_t size = as_feedback ? kFeedbackSize : kCommandSize;
    bytes.resize(size);
    std::uint8_t hdr[kFeedbackSize];
    if (as_feedback) {
      (void)encode_feedback(header(1, 1, 1), TxArray{}, hdr);
    } else {
      (void)encode_command(header(1, 1, 1), RxArray{}, hdr);
    }
    std::memcpy(bytes.data(), hdr, 8);
  }
  BusHeader h;
  std::uint8_t again[kFeedbackSize];
  if (as_feedback) {
    TxArray tx{};
    if (decode_feedback(bytes, h, tx) == WireStatus::kOk) {
      RC_ASSERT(encode_feedback(h, tx, again) == bytes.size());
      RC_ASSERT(std::memcmp(again, bytes.data(), bytes.size()) == 0);
    }
  } else {
    RxArray rx{};
    if (decode_command(bytes, h, rx) == WireStatus::kOk) {
      RC_ASSERT(encode_command(h, rx, again) == bytes.size());
      RC_ASSERT(std::memcmp(again, bytes.data(), bytes.size()) == 0);
    }
  }
}

TEST(DriveBusWire, SequenceNumbersCompareModulo2To32) {
  EXPECT_TRUE(sequence_newer(2, 1));
  EXPECT_FALSE(sequence_newer(1, 1));
  EXPECT_FALSE(sequence_newer(1, 2));
  EXPECT_TRUE(sequence_newer(3, 0xFFFFFFFEu)) << "wrap-around";
  EXPECT_FALSE(sequence_newer(0xFFFFFFFEu, 3));
}

TEST(DriveBusWire, ASequenceJumpBeyondTheWindowIsNotBelieved) {
  EXPECT_EQ(judge_sequence(2, 1, 4096), SequenceVerdict::kNext);
  EXPECT_EQ(judge_sequence(1 + 4096, 1, 4096), SequenceVerdict::kNext) << "the window's edge";
  EXPECT_EQ(judge_sequence(1 + 4097, 1, 4096), SequenceVerdict::kJump);
  EXPECT_EQ(judge_sequence(1 + 0x7FFFFFFFu, 1, 4096), SequenceVerdict::kJump) << "+2^31-1";
  EXPECT_EQ(judge_sequence(1, 1, 4096), SequenceVerdict::kOld);
  EXPECT_EQ(judge_sequence(1 + 0x80000000u, 1, 4096), SequenceVerdict::kOld) << "+2^31";
  EXPECT_EQ(judge_sequence(5, 0xFFFFFFF0u, 4096), SequenceVerdict::kNext) << "wrap-around";
}

// --- UDP over loopback ----------------------------------------------------------------------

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

TEST(InProcessDriveBus, HandsTheCommandsToTheDrivesAndReturnsTheirFeedback) {
  const config::Config& cfg = test::shipped_config();
  sim::ElasticPlant plant(cfg.robot, cfg.simulator);
  plant.reset(Pose::Zero());
  sim::DriveSet drives(cfg.drives, 1.0 / cfg.controller.sample_time, cfg.simulator.plant_rate);
  drives.reset(plant);
  DriveBusParams p = cfg.drive_bus;
  p.backend = DriveBusBackend::kInProcess;
  std::unique_ptr<DriveBus> bus = sim::make_drive_bus(p, &drives);
  EXPECT_THROW((void)sim::make_drive_bus(p, nullptr), std::invalid_argument);
  RxArray rx{};
  for (auto& r : rx) r = {cia402::kShutdown, cia402::kModeCyclicSyncTorque, 0.0};
  TxArray tx{};
  for (int k = 0; k < 1000 && cia402::state_of(tx[0].statusword) != cia402::State::kReadyToSwitchOn;
       ++k) {
    ASSERT_EQ(bus->exchange(rx, tx), BusStatus::kOk);
    drives.advance(plant);
  }
  EXPECT_EQ(cia402::state_of(tx[0].statusword), cia402::State::kReadyToSwitchOn);
  EXPECT_GT(bus->stats().cycles, 1u);
}

TEST(DriveBusParams, ShippedAndRefused) {
  const DriveBusParams& p = test::shipped_config().drive_bus;
  EXPECT_EQ(p.peer_host, "127.0.0.1") << "loopback by default";
  EXPECT_EQ(p.local_host, "127.0.0.1");
  EXPECT_EQ(p.session_timeout, 0.05);
  EXPECT_EQ(p.sequence_window, 4096u);
  const char* yaml = R"(
backend: udp
peer_host: 127.0.0.1
peer_port: 3402
local_host: 127.0.0.1
local_port: 0
timeout_cycles: 8
reply_wait: 0
session_timeout: 0.05
sequence_window: 4096
)";
  EXPECT_EQ(parse_drive_bus_params(ConfigNode::from_string(yaml, "t")).backend,
            DriveBusBackend::kUdp);
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"peer_host: 127.0.0.1", "peer_host: localhost"},
           {"local_host: 127.0.0.1", "local_host: 300.1.1.1"},
           {"peer_port: 3402", "peer_port: 0"},
           {"backend: udp", "backend: ethercat"},
           {"timeout_cycles: 8", "timeout_cycles: 0"},
           {"session_timeout: 0.05", "session_timeout: 0"},
           {"session_timeout: 0.05", "session_timeout: 11"},
           {"sequence_window: 4096", "sequence_window: 0"},
           {"sequence_window: 4096", "sequence_window: 2147483647"}}) {
    std::string bad = yaml;
    bad.replace(bad.find(from), from.size(), to);
    const std::string key = from.substr(0, from.find(':'));
    try {
      (void)parse_drive_bus_params(ConfigNode::from_string(bad, "drives.yaml"));
      ADD_FAILURE() << to << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace dartcatch::io
