// Malformed, truncated, oversized and hostile datagrams are rejected with a reason and counted;
// they never crash, overrun (ASan/UBSan in CI) or change the client's state. Runs the committed
// fuzz corpus (tests/fuzz/corpus/natnet: the real Motive captures and the encoder's packets)
// and seeded truncations / bit flips of it through the decoder, as the fuzz target does.
//
// DARTCATCH_WRITE_NATNET_CORPUS=<dir> ./test_io --gtest_filter=NatNetCorpus.Write regenerates
// the encoder part of the corpus.

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>

#include "io/natnet/byte_io.hpp"
#include "io/natnet/client.hpp"
#include "io/natnet/codec.hpp"
#include "natnet_test_util.hpp"
#include "support/alloc_counter.hpp"

namespace dartcatch::test::natnet {
namespace {

/// A client as the fuzz target holds it: connected to a 3.0 server on 127.0.0.1 (its NAT_CONNECT
/// goes to a port nobody listens on).
struct FedClient {
  NatNetClient client{test_params(free_udp_port())};
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  std::uint32_t server = htonl(INADDR_LOOPBACK);
  FedClient() {
    FrameTime t;
    client.begin_connect();
    EXPECT_FALSE(client.handle_datagram(capture("serverinfo_packet_v3.bin"), server, 1, *frame, t));
    EXPECT_TRUE(client.connected());
  }
  /// A rejected datagram must leave the handed-out frame alone.
  void feed(std::span<const std::uint8_t> d) {
    if (client.reconnect_needed()) {  // a run of undecodable frames: connect afresh
      FrameTime t;
      client.begin_connect();
      ASSERT_FALSE(
          client.handle_datagram(capture("serverinfo_packet_v3.bin"), server, 1, *frame, t));
    }
    frame->frame_number = -7;
    FrameTime t;
    if (!client.handle_datagram(d, server, 1'000'000'000, *frame, t)) {
      ASSERT_EQ(frame->frame_number, -7);
    }
    ASSERT_TRUE(is_supported(client.bitstream()));
  }
};

/// Decodes `d` as every message type and version; checks the invariants a caller relies on.
void decode_everything(std::span<const std::uint8_t> d, Frame& f, DecodeStats& stats,
                       FedClient* fed = nullptr) {
  if (fed != nullptr) fed->feed(d);
  for (const Version v : all_versions()) {
    const DecodeStatus s = decode_frame(d, v, f);
    stats.record(s);
    ASSERT_GE(f.legacy_count, 0);
    ASSERT_LE(f.legacy_count, kMaxLegacyMarkers);
    ASSERT_LE(f.rigid_body_count, kMaxRigidBodies);
    ASSERT_LE(f.labeled_count, kMaxLabeledMarkers);
    ASSERT_LE(f.asset_count, kMaxAssets);
    ASSERT_LE(f.asset_rigid_body_count, kMaxAssetRigidBodies);
    ASSERT_LE(f.asset_marker_count, kMaxAssetMarkers);
    ASSERT_LE(f.force_plate_count, kMaxAnalogDevices);
    ASSERT_LE(f.device_count, kMaxAnalogDevices);
    if (s == DecodeStatus::kOk) {
      // What decodes re-encodes and decodes to the same frame (differential check).
      static std::vector<std::uint8_t> out(kMaxDatagram);  // reused: this runs ~10^5 times
      static auto g = std::make_unique<Frame>();
      const std::size_t n = encode_frame(f, v, out);
      ASSERT_GT(n, 0u);
      ASSERT_EQ(decode_frame(std::span<const std::uint8_t>(out.data(), n), v, *g),
                DecodeStatus::kOk);
      // Marker sets and skeletons are counted, not re-encoded.
      ASSERT_EQ(frame_difference(f, *g), "");
    }
  }
  ServerInfo info;
  stats.record(decode_server_info(d, info));
  EchoResponse e;
  stats.record(decode_echo_response(d, e));
  Response r;
  if (decode_response(d, r) == DecodeStatus::kOk && !r.is_value) {
    ASSERT_LE(r.text.data() + r.text.size(), reinterpret_cast<const char*>(d.data() + d.size()));
  }
  ConnectRequest c;
  (void)decode_connect(d, c);
  std::uint64_t t;
  (void)decode_echo_request(d, t);
}

std::vector<std::vector<std::uint8_t>> corpus() {
  std::vector<std::vector<std::uint8_t>> files;
  for (const auto& entry : std::filesystem::directory_iterator(corpus_dir())) {
    if (entry.is_regular_file()) files.push_back(read_file(entry.path()));
  }
  return files;
}

TEST(NatNetCorpus, HasCapturesAndEncoderPackets) {
  int motive = 0;
  int encoder = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus_dir())) {
    const std::string name = entry.path().filename().string();
    motive += name.rfind("motive_", 0) == 0 ? 1 : 0;
    encoder += name.rfind("encoder_", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(motive, 9);  // + regression_* inputs found by the fuzzer
  EXPECT_GE(encoder, 10);
}

TEST(NatNetCorpus, EveryFileAndMutationIsHandled) {
  auto f = std::make_unique<Frame>();
  DecodeStats stats;
  std::mt19937 rng(20261213);
  const auto files = corpus();
  ASSERT_FALSE(files.empty());
  int cases = 0;
  FedClient fed;
  for (const auto& file : files) {
    decode_everything(file, *f, stats, &fed);
    // Every truncation.
    for (std::size_t n = 0; n < file.size(); ++n) {
      decode_everything(std::span<const std::uint8_t>(file.data(), n), *f, stats, &fed);
      ++cases;
    }
    // Seeded bit flips, byte overwrites with extreme values, and header-size lies.
    for (int k = 0; k < 300; ++k) {
      std::vector<std::uint8_t> m = file;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !m.empty(); ++e) {
        const std::size_t at = rng() % m.size();
        switch (rng() % 3) {
          case 0:
            m[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
            break;
          case 1:
            m[at] = (rng() % 2) != 0 ? 0xFF : 0x7F;
            break;
          default:
            m[at] = static_cast<std::uint8_t>(rng());
            break;
        }
      }
      if (rng() % 8 == 0 && m.size() >= 4) {
        const auto lie = static_cast<std::uint16_t>(rng());
        std::memcpy(m.data() + 2, &lie, 2);
      }
      SCOPED_TRACE("corpus file of " + std::to_string(file.size()) + " bytes, mutation " +
                   std::to_string(k));
      decode_everything(m, *f, stats, &fed);
      ++cases;
    }
  }
  EXPECT_GT(cases, 5000);
  // The mutations must reach the interesting rejections, else the test exercises nothing.
  EXPECT_GT(stats[DecodeStatus::kOk], 0u);
  EXPECT_GT(stats[DecodeStatus::kTruncated], 0u);
  EXPECT_GT(stats[DecodeStatus::kBadMessageId], 0u);
  EXPECT_GT(stats[DecodeStatus::kSizeMismatch], 0u);
  EXPECT_GT(stats[DecodeStatus::kBadCount], 0u);
}

TEST(NatNetHostile, CountsAndSizes) {
  auto f = std::make_unique<Frame>();
  const Version v30{3, 0, 0, 0};
  EXPECT_EQ(decode_frame(hostile_frame(3, 3), v30, *f), DecodeStatus::kOk);
  EXPECT_EQ(f->labeled_count, 3);
  EXPECT_EQ(decode_frame(hostile_frame(INT32_MAX, 3), v30, *f), DecodeStatus::kTruncated);
  EXPECT_EQ(decode_frame(hostile_frame(-1, 3), v30, *f), DecodeStatus::kBadCount);
  EXPECT_EQ(decode_frame(hostile_frame(4, 3), v30, *f), DecodeStatus::kTruncated);
  EXPECT_EQ(decode_frame(hostile_frame(2, 3), v30, *f), DecodeStatus::kSizeMismatch);
  // More markers than the fixed capacity, all present: "too many", and nothing overrun.
  EXPECT_EQ(decode_frame(hostile_frame(kMaxLabeledMarkers + 1, kMaxLabeledMarkers + 1), v30, *f),
            DecodeStatus::kTooManyItems);
  EXPECT_EQ(decode_frame(hostile_frame(kMaxLabeledMarkers, kMaxLabeledMarkers), v30, *f),
            DecodeStatus::kOk);
  // nDataBytes larger than the datagram: truncated; a datagram larger than any packet: oversized.
  auto d = hostile_frame(3, 3);
  d[2] = 0xFF;
  d[3] = 0xFF;
  EXPECT_EQ(decode_frame(d, v30, *f), DecodeStatus::kTruncated);
  std::vector<std::uint8_t> huge(kMaxDatagram + 1, 0);
  huge[0] = 7;
  EXPECT_EQ(decode_frame(huge, v30, *f), DecodeStatus::kOversized);
  EXPECT_EQ(decode_frame(std::span<const std::uint8_t>(), v30, *f), DecodeStatus::kTruncated);
  // Wrong message type.
  EXPECT_EQ(decode_frame(capture("serverinfo_packet_v3.bin"), v30, *f),
            DecodeStatus::kBadMessageId);
}

TEST(NatNetHostile, SectionByteCountsAreChecked) {
  auto f = std::make_unique<Frame>();
  f->frame_number = 5;
  f->labeled_count = 2;
  std::array<std::uint8_t, 1024> out{};
  const Version v41{4, 1, 0, 0};
  const std::size_t n = encode_frame(*f, v41, out);
  ASSERT_GT(n, 0u);
  // Labeled section: the 6th (count, bytes) pair, at 8 + 5·8 = 48: byte count at 52.
  std::int32_t bytes = 0;
  std::memcpy(&bytes, out.data() + 52, 4);
  ASSERT_EQ(bytes, 2 * 26);
  auto g = std::make_unique<Frame>();
  for (const std::int32_t lie : {bytes - 1, bytes + 1, -1, INT32_MAX}) {
    auto m = out;
    std::memcpy(m.data() + 52, &lie, 4);
    const DecodeStatus s = decode_frame(std::span<const std::uint8_t>(m.data(), n), v41, *g);
    EXPECT_NE(s, DecodeStatus::kOk) << "byte count " << lie;
  }
}

TEST(NatNetHostile, ServerInfoAndStrings) {
  ServerInfo info;
  auto d = capture("serverinfo_packet_v3.bin");
  // A name without NUL in its 256-byte field is cut at the field, not read past it.
  auto m = d;
  std::fill(m.begin() + 4, m.begin() + 260, 'A');
  ASSERT_EQ(decode_server_info(m, info), DecodeStatus::kOk);
  EXPECT_EQ(info.name().size(), 255u);  // kept NUL-terminated in the fixed array
  // 3.0 server info cut before its clock fields.
  EXPECT_EQ(decode_server_info(std::span<const std::uint8_t>(d.data(), 4 + 270), info),
            DecodeStatus::kTruncated);
  // A response string without NUL.
  std::vector<std::uint8_t> r = {3, 0, 5, 0, 'h', 'e', 'l', 'l', 'o'};
  Response resp;
  EXPECT_EQ(decode_response(r, resp), DecodeStatus::kBadString);
  // A marker-set name without NUL.
  std::vector<std::uint8_t> fr = {7, 0, 13, 0, 1, 0, 0, 0, 1, 0, 0, 0, 'a', 'b', 'c', 'd', 'e'};
  Frame f;
  EXPECT_EQ(decode_frame(fr, {3, 0, 0, 0}, f), DecodeStatus::kBadString);
}

TEST(NatNetHostile, ClientStateSurvivesGarbage) {
  // Feed the client's datagram handler mutated packets from the server's address: it counts
  // them, returns only well-formed increasing frames, and its server info / clock stay intact.
  // Mutated server infos are unsolicited (no NAT_CONNECT outstanding); a run of frames that do
  // not decode is taken for a version change, after which the test connects afresh.
  NatNetParams p = test_params(free_udp_port());
  NatNetClient client(p);
  in_addr server{};
  inet_pton(AF_INET, "127.0.0.1", &server);
  auto f = std::make_unique<Frame>();
  FrameTime t;
  const auto info = capture("serverinfo_packet_v3.bin");
  client.begin_connect();
  ASSERT_FALSE(client.handle_datagram(info, server.s_addr, 1000, *f, t));
  ASSERT_TRUE(client.connected());
  const auto frame = capture("mocapframe_packet_v3.bin");
  ASSERT_TRUE(client.handle_datagram(frame, server.s_addr, 2000, *f, t));
  EXPECT_EQ(f->frame_number, 162734);
  // The same frame again is stale; from another host it is ignored.
  EXPECT_FALSE(client.handle_datagram(frame, server.s_addr, 3000, *f, t));
  EXPECT_EQ(client.stats().stale_frames, 1u);
  in_addr other{};
  inet_pton(AF_INET, "127.0.0.2", &other);
  EXPECT_FALSE(client.handle_datagram(frame, other.s_addr, 3000, *f, t));
  EXPECT_EQ(client.stats().foreign_host, 1u);

  std::mt19937 rng(99);
  std::uint64_t rejected = 0;
  for (int k = 0; k < 3000; ++k) {
    std::vector<std::uint8_t> m = (k % 2) != 0 ? frame : info;
    const std::size_t at = rng() % m.size();
    m[at] = static_cast<std::uint8_t>(rng());
    if (k % 5 == 0) m.resize(rng() % m.size());
    if (client.reconnect_needed()) {
      client.begin_connect();
      ASSERT_FALSE(client.handle_datagram(info, server.s_addr, 4000 + k, *f, t));
      ASSERT_TRUE(client.connected());
    }
    const std::int32_t before = f->frame_number;
    AllocationScope scope;
    const bool got = client.handle_datagram(m, server.s_addr, 4000 + k, *f, t);
    ASSERT_EQ(scope.count(), 0u);
    if (!got) {
      EXPECT_EQ(f->frame_number, before) << "a rejected datagram changed the output, k=" << k;
      ++rejected;
    } else {
      std::int32_t number = 0;
      std::memcpy(&number, m.data() + 4, 4);
      EXPECT_EQ(f->frame_number, number) << "k=" << k;
    }
  }
  EXPECT_GT(rejected, 1000u);
  EXPECT_GT(client.stats().decode.failures(), 0u);
  EXPECT_GT(client.stats().unsolicited_replies, 0u);
  EXPECT_TRUE(client.connected() || client.reconnect_needed());
  EXPECT_TRUE(is_supported(client.bitstream()));  // never switched to an unsupported version
}

TEST(NatNetCorpus, Write) {
  const char* dir = std::getenv("DARTCATCH_WRITE_NATNET_CORPUS");
  if (dir == nullptr) GTEST_SKIP() << "set DARTCATCH_WRITE_NATNET_CORPUS=<dir> to write";
  std::mt19937 rng(1);
  auto f = std::make_unique<Frame>();
  std::vector<std::uint8_t> out(kMaxDatagram);
  auto write = [&](const std::string& name, std::size_t n) {
    ASSERT_GT(n, 0u);
    std::ofstream(std::filesystem::path(dir) / ("encoder_" + name), std::ios::binary)
        .write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(n));
  };
  for (const Version v : all_versions()) {
    for (int k = 0; k < 2; ++k) {
      random_frame(rng, v, *f, k == 0 ? 3 : 12);
      write("frame_v" + std::to_string(v.major) + std::to_string(v.minor) + "_" +
                std::to_string(k) + ".bin",
            encode_frame(*f, v, out));
    }
  }
  ServerInfo info;
  std::memcpy(info.application_name.data(), "Motive", 7);
  info.natnet_version = {4, 1, 0, 0};
  info.clock_frequency = 10'000'000;
  write("serverinfo_v41.bin", encode_server_info(info, out));
  write("echoresponse.bin", encode_echo_response({12345, 67890}, out));
  write("response_value.bin", encode_response_value(0x42f00000u, out));
  write("response_text.bin", encode_response_text("Bitstream,4.1", out));
  write("connect_v41.bin", encode_connect("Dartcatch", {4, 1, 0, 0}, out));
  write("keepalive.bin", encode_empty(MessageId::kKeepAlive, out));
}

}  // namespace
}  // namespace dartcatch::test::natnet
