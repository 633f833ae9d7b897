// Encoder → decoder round trips for every bitstream version (3.0, 3.1, 4.0, 4.1, 4.2), the
// worked 4.1 example of shared/spec/natnet.md §11 byte for byte, and the version gates of §5
// (byte counts, assets, precision timestamps from 4.1; suffix 46 vs 54 bytes, §9.1).

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <memory>

#include "io/natnet/codec.hpp"
#include "natnet_test_util.hpp"
#include "support/alloc_counter.hpp"

namespace dartcatch::test::natnet {
namespace {

TEST(NatNetRoundTrip, WorkedExample41IsByteExact) {
  // §11: frame 42, one RB (id 7, pos (1,2,3), q (0,0,0,1), error 0, params 1), timestamp 0.5,
  // ticks 1000/1100/1200, precision 0/0, params 0: 164 bytes.
  const std::vector<std::uint8_t> expected = {
      0x07, 0x00, 0xa0, 0x00, 0x2a, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x26, 0x00,
      0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x40, 0x00,
      0x00, 0x40, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0xe0, 0x3f, 0xe8, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x4c,
      0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xb0, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  ASSERT_EQ(expected.size(), 164u);
  auto f = std::make_unique<Frame>();
  f->frame_number = 42;
  f->rigid_body_count = 1;
  f->rigid_bodies[0] = {7, {1, 2, 3}, {0, 0, 0, 1}, 0.0f, 1};
  f->suffix.timestamp = 0.5;
  f->suffix.mid_exposure_ticks = 1000;
  f->suffix.data_received_ticks = 1100;
  f->suffix.transmit_ticks = 1200;
  std::array<std::uint8_t, 1024> out{};
  const std::size_t n = encode_frame(*f, {4, 1, 0, 0}, out);
  ASSERT_EQ(n, expected.size());
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(out[i], expected[i]) << "byte " << i;

  auto g = std::make_unique<Frame>();
  ASSERT_EQ(decode_frame(expected, {4, 1, 0, 0}, *g), DecodeStatus::kOk);
  EXPECT_EQ(frame_difference(*f, *g), "");
  // Params sit at datagram offset 4 + nDataBytes − 6 (§6.6, PC41 `Unpack`): 158.
  f->suffix.params = kFrameRecording | kFrameBitstreamChanged;
  ASSERT_EQ(encode_frame(*f, {4, 1, 0, 0}, out), 164u);
  EXPECT_EQ(out[158], 0x09);
  // §11: for 4.0 drop the 8 byte counts, the asset section and the precision fields.
  EXPECT_EQ(encode_frame(*f, {4, 0, 0, 0}, out), 164u - 8 * 4 - 4 - 8);
}

TEST(NatNetRoundTrip, SuffixSizeByVersion) {
  auto f = std::make_unique<Frame>();
  std::array<std::uint8_t, 256> out{};
  // Empty frame: header 4 + frame number 4 + 7 counts (3.x/4.0) + suffix 46.
  EXPECT_EQ(encode_frame(*f, {3, 0, 0, 0}, out), 4u + 4 + 7 * 4 + 46);
  EXPECT_EQ(encode_frame(*f, {3, 1, 0, 0}, out), 4u + 4 + 7 * 4 + 46);
  EXPECT_EQ(encode_frame(*f, {4, 0, 0, 0}, out), 4u + 4 + 7 * 4 + 46);
  // 4.1: 8 sections (assets added), each count + byte count, suffix 54.
  EXPECT_EQ(encode_frame(*f, {4, 1, 0, 0}, out), 4u + 4 + 8 * 8 + 54);
  EXPECT_EQ(encode_frame(*f, {4, 2, 0, 0}, out), 4u + 4 + 8 * 8 + 54);
  EXPECT_EQ(encode_frame(*f, {2, 9, 0, 0}, out), 0u);  // unsupported: nothing written
}

RC_GTEST_PROP(NatNetRoundTrip, EveryVersionDecodesWhatWasEncoded, (std::uint32_t seed)) {
  std::mt19937 rng(seed);
  auto f = std::make_unique<Frame>();
  auto g = std::make_unique<Frame>();
  std::vector<std::uint8_t> out(kMaxDatagram);
  for (const Version v : all_versions()) {
    random_frame(rng, v, *f);
    const std::size_t n = encode_frame(*f, v, out);
    RC_ASSERT(n > 0u);
    const std::span<const std::uint8_t> d(out.data(), n);
    const DecodeStatus s = decode_frame(d, v, *g);
    if (s != DecodeStatus::kOk || !frame_difference(*f, *g).empty()) {
      RC_FAIL("seed " + std::to_string(seed) + " version " + to_string(v) + ": " +
              std::string(io::natnet::to_string(s)) + " " + frame_difference(*f, *g));
    }
    // Trailing bytes after nDataBytes are allowed (§9.6).
    std::vector<std::uint8_t> padded(out.begin(), out.begin() + static_cast<long>(n));
    padded.insert(padded.end(), 7, 0);
    RC_ASSERT(decode_frame(padded, v, *g) == DecodeStatus::kOk);
  }
}

TEST(NatNetRoundTrip, ServerPacketsRoundTrip) {
  std::array<std::uint8_t, 512> out{};
  ServerInfo info;
  std::memcpy(info.application_name.data(), "Motive", 7);
  info.application_version = {3, 1, 2, 0};
  info.natnet_version = {4, 1, 0, 0};
  info.clock_frequency = 10'000'000;
  info.data_port = 1511;
  info.multicast = true;
  info.multicast_group = {239, 255, 42, 99};
  const std::size_t n = encode_server_info(info, out);
  ASSERT_EQ(n, 4u + 279u);  // §3.2
  ServerInfo back;
  ASSERT_EQ(decode_server_info(std::span<const std::uint8_t>(out.data(), n), back),
            DecodeStatus::kOk);
  EXPECT_EQ(back.name(), "Motive");
  EXPECT_EQ(back.natnet_version, info.natnet_version);
  EXPECT_EQ(back.application_version, info.application_version);
  EXPECT_EQ(back.clock_frequency, info.clock_frequency);
  EXPECT_EQ(back.data_port, 1511);
  EXPECT_TRUE(back.multicast);
  EXPECT_EQ(back.multicast_group, info.multicast_group);
  // A 2.x server has no clock info (§3.2): 264 bytes, and the decoder does not ask for more.
  info.natnet_version = {2, 9, 0, 0};
  const std::size_t n2 = encode_server_info(info, out);
  ASSERT_EQ(n2, 4u + 264u);
  ASSERT_EQ(decode_server_info(std::span<const std::uint8_t>(out.data(), n2), back),
            DecodeStatus::kOk);
  EXPECT_EQ(back.clock_frequency, 0u);

  EchoResponse e{0x0102030405060708ull, 1416498545924ull}, e2;
  const std::size_t ne = encode_echo_response(e, out);
  ASSERT_EQ(ne, 20u);  // [CAP] size 16 + header
  ASSERT_EQ(decode_echo_response(std::span<const std::uint8_t>(out.data(), ne), e2),
            DecodeStatus::kOk);
  EXPECT_EQ(e2.echoed, e.echoed);
  EXPECT_EQ(e2.server_ticks, e.server_ticks);

  Response r;
  const std::size_t nv = encode_response_value(0x42f00000u, out);  // FrameRate 120.0 [CAP]
  ASSERT_EQ(decode_response(std::span<const std::uint8_t>(out.data(), nv), r), DecodeStatus::kOk);
  EXPECT_TRUE(r.is_value);
  float rate = 0;
  std::memcpy(&rate, &r.value, 4);
  EXPECT_EQ(rate, 120.0f);
  for (const char* text : {"Bitstream,4.1", "abc", ""}) {
    const std::size_t nt = encode_response_text(text, out);
    ASSERT_EQ(decode_response(std::span<const std::uint8_t>(out.data(), nt), r), DecodeStatus::kOk);
    EXPECT_FALSE(r.is_value) << text;
    EXPECT_EQ(r.text, text);
  }
  // Request strings count their NUL ("FrameRate\0" → 10, §2).
  EXPECT_EQ(encode_string_message(MessageId::kRequest, "FrameRate", out), 4u + 10u);
  EXPECT_EQ(out[2], 10);
  std::uint64_t t = 0;
  const std::size_t nq = encode_echo_request(278554190u, out);
  ASSERT_EQ(nq, 12u);
  ASSERT_EQ(decode_echo_request(std::span<const std::uint8_t>(out.data(), nq), t),
            DecodeStatus::kOk);
  EXPECT_EQ(t, 278554190u);
}

TEST(NatNetRoundTrip, EncoderRefusesWhatDoesNotFit) {
  auto f = std::make_unique<Frame>();
  std::mt19937 rng(7);
  random_frame(rng, {4, 1, 0, 0}, *f);
  std::array<std::uint8_t, 64> small{};
  EXPECT_EQ(encode_frame(*f, {4, 1, 0, 0}, small), 0u);
  // A frame whose payload would exceed the 16-bit size field is refused, not wrapped.
  f->clear();
  f->labeled_count = kMaxLabeledMarkers;
  f->force_plate_count = 1;
  f->force_plates[0] = {1, 8, 2000};  // 8 × 2000 floats = 64 000 bytes
  std::vector<std::uint8_t> big(2 * kMaxDatagram);
  EXPECT_EQ(encode_frame(*f, {4, 1, 0, 0}, big), 0u);
}

TEST(NatNetRoundTrip, DecodeAndEncodeDoNotAllocate) {
  auto f = std::make_unique<Frame>();
  auto g = std::make_unique<Frame>();
  std::mt19937 rng(11);
  std::vector<std::uint8_t> out(kMaxDatagram);
  for (const Version v : all_versions()) {
    random_frame(rng, v, *f);
    AllocationScope scope;
    const std::size_t n = encode_frame(*f, v, out);
    const DecodeStatus s = decode_frame(std::span<const std::uint8_t>(out.data(), n), v, *g);
    EXPECT_EQ(scope.count(), 0u) << to_string(v);
    EXPECT_EQ(s, DecodeStatus::kOk);
  }
}

}  // namespace
}  // namespace dartcatch::test::natnet
