// Conformance: the real Motive 2.1 packets (NatNet 3.0; mje-nz/python_natnet test_data, copied
// to tests/fuzz/corpus/natnet/motive_*) decode to the values of shared/spec/natnet.md §3.2,
// §6.1, §6.2, §6.6 and §10. Values quoted there to 5 digits are checked to that precision; the
// latencies "0.88 ms and 5.50 ms" to 0.005 ms.

#include <gtest/gtest.h>

#include "io/natnet/clock.hpp"
#include "io/natnet/codec.hpp"
#include "natnet_test_util.hpp"

namespace dartcatch::test::natnet {
namespace {

TEST(NatNetCapture, ServerInfo) {
  const auto d = capture("serverinfo_packet_v3.bin");
  ASSERT_EQ(d.size(), 283u);
  ServerInfo info;
  ASSERT_EQ(decode_server_info(d, info), DecodeStatus::kOk);
  EXPECT_EQ(info.name(), "Motive");  // junk after the NUL ignored (§3.2)
  EXPECT_EQ(info.application_version, (Version{2, 1, 0, 0}));
  EXPECT_EQ(info.natnet_version, (Version{3, 0, 0, 0}));
  EXPECT_EQ(info.clock_frequency, 3312787u);
  EXPECT_EQ(info.data_port, 1511);
  EXPECT_TRUE(info.multicast);
  EXPECT_EQ(info.multicast_group, (std::array<std::uint8_t, 4>{239, 255, 42, 99}));
}

TEST(NatNetCapture, FrameOfData162734) {
  const auto d = capture("mocapframe_packet_v3.bin");
  ASSERT_EQ(d.size(), 336u);
  Frame f;
  ASSERT_EQ(decode_frame(d, {3, 0, 0, 0}, f), DecodeStatus::kOk);
  EXPECT_EQ(f.frame_number, 162734);
  EXPECT_EQ(f.marker_sets, 0);
  // §6.4: the legacy list holds the 5 rigid-body marker positions, not the unlabeled one.
  ASSERT_EQ(f.legacy_count, 5);
  ASSERT_EQ(f.rigid_body_count, 1);
  const RigidBody& rb = f.rigid_bodies[0];
  EXPECT_EQ(rb.id, 2);
  EXPECT_NEAR(rb.position[0], 0.17445, 5e-6);
  EXPECT_NEAR(rb.position[1], 1.44713, 5e-6);
  EXPECT_NEAR(rb.position[2], -0.73430, 5e-6);
  EXPECT_NEAR(rb.rotation[0], -0.05459, 5e-6);
  EXPECT_NEAR(rb.rotation[1], 0.50995, 5e-6);
  EXPECT_NEAR(rb.rotation[2], 0.04370, 5e-6);
  EXPECT_NEAR(rb.rotation[3], -0.85736, 5e-6);
  EXPECT_NEAR(rb.mean_error, 0.000515, 5e-7);
  EXPECT_EQ(rb.params, 1);
  EXPECT_EQ(f.skeletons, 0);
  ASSERT_EQ(f.labeled_count, 6);
  for (int i = 0; i < 5; ++i) {
    const Marker& m = f.labeled_markers[static_cast<std::size_t>(i)];
    SCOPED_TRACE(i);
    EXPECT_EQ(m.id, 131073 + i);
    EXPECT_EQ(m.model_id(), 2);
    EXPECT_EQ(m.member_id(), i + 1);
    EXPECT_EQ(m.params, kMarkerPointCloudSolved | kMarkerHasModel);  // 10
    // the legacy list repeats these positions exactly
    EXPECT_EQ(m.position, f.legacy_markers[static_cast<std::size_t>(i)]);
    EXPECT_GT(m.size, 0.019f);  // "≈ 0.02" m (§7)
    EXPECT_LT(m.size, 0.022f);
    EXPECT_GE(m.residual, 0.000207f);  // §6.2: 0.000207 … 0.000689 m
    EXPECT_LE(m.residual, 0.000690f);
  }
  EXPECT_NEAR(f.labeled_markers[0].residual, 0.000207, 5e-7);
  EXPECT_NEAR(f.labeled_markers[2].residual, 0.000689, 5e-7);
  const Marker& u = f.labeled_markers[5];
  EXPECT_EQ(u.id, 50007);
  EXPECT_EQ(u.model_id(), 0);
  EXPECT_EQ(u.member_id(), 50007);
  EXPECT_EQ(u.params, kMarkerPointCloudSolved | kMarkerUnlabeled);  // 18
  EXPECT_EQ(f.force_plate_count, 0);
  EXPECT_EQ(f.device_count, 0);
  EXPECT_NEAR(f.suffix.timestamp, 162734.0 / 120.0, 1e-9);  // 1356.11667 s, 1/120 s steps
  EXPECT_EQ(f.suffix.mid_exposure_ticks, 1416497730518u);
  EXPECT_EQ(f.suffix.data_received_ticks, 1416497745808u);
  EXPECT_EQ(f.suffix.transmit_ticks, 1416497748722u);
  EXPECT_EQ(f.suffix.params, 0);

  // §6.6: software latency 0.88 ms, system latency 5.50 ms (SampleClient printed the same).
  ServerClock clock;
  clock.set_frequency(3312787);
  const FrameTime t = clock.frame_time(f.suffix, 1'000'000'000);
  ASSERT_TRUE(t.latency.has_system);
  EXPECT_NEAR(t.latency.software * 1e3, 0.88, 0.005);
  EXPECT_NEAR(t.latency.system * 1e3, 5.50, 0.005);
  EXPECT_FALSE(t.synchronised);
  EXPECT_EQ(t.capture_ns, 1'000'000'000 - clock.ticks_to_ns(1416497748722u - 1416497730518u));
}

TEST(NatNetCapture, OccludedFrame269007) {
  const auto d = capture("mocapframe_packet_occluded_v3.bin");
  ASSERT_EQ(d.size(), 365u);
  Frame f;
  ASSERT_EQ(decode_frame(d, {3, 0, 0, 0}, f), DecodeStatus::kOk);
  EXPECT_EQ(f.frame_number, 269007);
  EXPECT_EQ(f.marker_sets, 2);  // "FakeTree" and "all" (§6.4)
  EXPECT_EQ(f.marker_set_markers, 10);
  EXPECT_EQ(f.legacy_count, 0);
  ASSERT_EQ(f.rigid_body_count, 1);
  EXPECT_EQ(f.rigid_bodies[0].id, 7);
  ASSERT_EQ(f.labeled_count, 4);
  EXPECT_EQ(f.labeled_markers[0].params,
            io::natnet::kMarkerOccluded | kMarkerPointCloudSolved | kMarkerHasModel);  // 11
  for (int i = 1; i < 4; ++i) EXPECT_EQ(f.labeled_markers[static_cast<std::size_t>(i)].params, 10);
  EXPECT_EQ(f.labeled_markers[0].model_id(), 7);
  EXPECT_NEAR(f.suffix.timestamp, 269007.0 / 30.0, 1e-6);  // 8966.9 s
}

TEST(NatNetCapture, EchoResponse) {
  const auto d = capture("echoresponse_packet_v3.bin");
  EchoResponse e;
  ASSERT_EQ(decode_echo_response(d, e), DecodeStatus::kOk);
  std::uint64_t request_time = 0;
  ASSERT_EQ(decode_echo_request(capture("echorequest_packet_v3.bin"), request_time),
            DecodeStatus::kOk);
  EXPECT_EQ(e.echoed, request_time);  // the reply echoes the request's client time
  EXPECT_EQ(e.echoed, 278554190u);
  // §3.3: the server ticks are on the frame clock (1416497739791… ≈ frame 162734's ticks).
  EXPECT_EQ(e.server_ticks, 1416498545924u);
}

TEST(NatNetCapture, ConnectAndDiscoveryAreNatNetLib30) {
  for (const char* name : {"connect_packet_v3.bin", "discovery_packet_v3.bin"}) {
    SCOPED_TRACE(name);
    const auto d = capture(name);
    Header h;
    std::span<const std::uint8_t> payload;
    ASSERT_EQ(decode_header(d, h, payload), DecodeStatus::kOk);
    EXPECT_EQ(payload.size(), 264u);  // §3.1: sSender
  }
  ConnectRequest r;
  EXPECT_EQ(decode_connect(capture("connect_packet_v3.bin"), r), DecodeStatus::kOk);
  // Our encoder writes the same 3.0 form.
  std::array<std::uint8_t, 512> out{};
  const std::size_t n = encode_connect("NatNetLib", {3, 0, 0, 0}, out);
  const auto real = capture("connect_packet_v3.bin");
  ASSERT_EQ(n, real.size());
  EXPECT_TRUE(std::equal(real.begin(), real.end(), out.begin()));
  // The 4.x form: 273 bytes (§3.1), requested version at payload bytes 265..268.
  const std::size_t n4 = encode_connect("Dartcatch", {4, 1, 0, 0}, out);
  EXPECT_EQ(n4, 4u + 273u);
  ASSERT_EQ(decode_connect(std::span<const std::uint8_t>(out.data(), n4), r), DecodeStatus::kOk);
  EXPECT_EQ(r.requested, (Version{4, 1, 0, 0}));
}

TEST(NatNetCapture, RequestModelDefIsFourBytes) {
  const auto d = capture("requestmodeldef_packet_v3.bin");
  std::array<std::uint8_t, 16> out{};
  const std::size_t n = encode_empty(MessageId::kRequestModelDef, out);
  ASSERT_EQ(n, d.size());
  EXPECT_TRUE(std::equal(d.begin(), d.end(), out.begin()));  // 04 00 00 00 [CAP]
}

TEST(NatNetCapture, FrameReEncodesByteExact) {
  // The real 3.0 frame has no marker sets: decode → encode reproduces it byte for byte.
  const auto d = capture("mocapframe_packet_v3.bin");
  Frame f;
  ASSERT_EQ(decode_frame(d, {3, 0, 0, 0}, f), DecodeStatus::kOk);
  std::array<std::uint8_t, 1024> out{};
  const std::size_t n = encode_frame(f, {3, 0, 0, 0}, out);
  ASSERT_EQ(n, d.size());
  EXPECT_TRUE(std::equal(d.begin(), d.end(), out.begin()));
  ServerInfo info;
  ASSERT_EQ(decode_server_info(capture("serverinfo_packet_v3.bin"), info), DecodeStatus::kOk);
  EXPECT_EQ(encode_server_info(info, out), 283u);
}

TEST(NatNetCapture, FrameDecodedWithWrongVersionIsRejected) {
  // A 3.0 frame read as 4.1 has no byte counts where 4.1 expects them: rejected, not garbage.
  const auto d = capture("mocapframe_packet_v3.bin");
  Frame f;
  EXPECT_NE(decode_frame(d, {4, 1, 0, 0}, f), DecodeStatus::kOk);
  EXPECT_EQ(decode_frame(d, {4, 0, 0, 0}, f), DecodeStatus::kOk);  // same layout (§5)
  EXPECT_EQ(decode_frame(d, {2, 9, 0, 0}, f), DecodeStatus::kUnsupportedVersion);
  EXPECT_EQ(decode_frame(d, {5, 0, 0, 0}, f), DecodeStatus::kUnsupportedVersion);
}

}  // namespace
}  // namespace dartcatch::test::natnet
