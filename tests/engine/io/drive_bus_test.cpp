// The drive bus (issue 7, "Drive bus"; docs/drive-bus.md), without sockets: the wire codec and
// a fuzz-ish property over random bytes, the in-process backend, and the bus parameters. The
// UDP backend and the simulator's end over loopback: drive_bus_udp_test.cpp.

#include "io/drive_bus/drive_bus.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "engine/io/drive_bus_test_util.hpp"
#include "io/drive_bus/wire.hpp"
#include "sim/cia402_drive.hpp"
#include "sim/elastic_plant.hpp"
#include "sim/in_process_drive_bus.hpp"
#include "support/test_config.hpp"

namespace dartcatch::io {
namespace {

using namespace bus_test;  // NOLINT(google-build-using-namespace): the tests' samples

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
