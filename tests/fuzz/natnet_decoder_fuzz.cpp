// libFuzzer target over the NatNet decoder (docs/natnet.md, docs/benchmarks.md "NatNet fuzzing").
// One input = one datagram. It is decoded as every message and every supported bitstream
// version; a frame that decodes must satisfy the capacity invariants and survive an
// encode → decode round trip unchanged; and it is fed to a real client's datagram handler
// (connected to a 3.0 server once at start-up) to check that no datagram breaks its state.
// Crashes, ASan/UBSan reports and __builtin_trap() are findings.
//
//   cmake -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DDARTCATCH_BUILD_FUZZERS=ON \
//         -DDARTCATCH_BUILD_TESTS=OFF -DDARTCATCH_BUILD_BENCHMARKS=OFF -DDARTCATCH_BUILD_APPS=OFF
//   ninja -C build-fuzz natnet_decoder_fuzz
//   build-fuzz/tests/fuzz/natnet_decoder_fuzz -max_total_time=300 tests/fuzz/corpus/natnet

#include <arpa/inet.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>

#include "io/natnet/client.hpp"
#include "io/natnet/codec.hpp"

namespace {

using namespace dartcatch::io::natnet;

constexpr std::array<Version, 5> kVersions = {Version{3, 0, 0, 0}, Version{3, 1, 0, 0},
                                              Version{4, 0, 0, 0}, Version{4, 1, 0, 0},
                                              Version{4, 2, 0, 0}};

void check(bool ok) {
  if (!ok) __builtin_trap();
}

bool same_frame(const Frame& a, const Frame& b) {
  auto eq = [](const auto& x, const auto& y, int n) {
    return std::memcmp(x.data(), y.data(), sizeof(x[0]) * static_cast<std::size_t>(n)) == 0;
  };
  // Records are compared field by field through memcmp of whole structs, which is safe here
  // because the frames were value-initialised (padding zero) and written field-wise.
  auto bodies = [](const auto& x, const auto& y, int n) {
    for (int i = 0; i < n; ++i) {
      const RigidBody& p = x[static_cast<std::size_t>(i)];
      const RigidBody& q = y[static_cast<std::size_t>(i)];
      if (p.id != q.id || std::memcmp(&p.position, &q.position, 12) != 0 ||
          std::memcmp(&p.rotation, &q.rotation, 16) != 0 ||
          std::memcmp(&p.mean_error, &q.mean_error, 4) != 0 || p.params != q.params) {
        return false;
      }
    }
    return true;
  };
  auto markers = [](const auto& x, const auto& y, int n) {
    for (int i = 0; i < n; ++i) {
      const Marker& p = x[static_cast<std::size_t>(i)];
      const Marker& q = y[static_cast<std::size_t>(i)];
      if (p.id != q.id || std::memcmp(&p.position, &q.position, 12) != 0 ||
          std::memcmp(&p.size, &q.size, 4) != 0 || p.params != q.params ||
          std::memcmp(&p.residual, &q.residual, 4) != 0) {
        return false;
      }
    }
    return true;
  };
  return a.frame_number == b.frame_number && a.legacy_count == b.legacy_count &&
         eq(a.legacy_markers, b.legacy_markers, a.legacy_count) &&
         a.rigid_body_count == b.rigid_body_count &&
         bodies(a.rigid_bodies, b.rigid_bodies, a.rigid_body_count) &&
         a.asset_count == b.asset_count && a.asset_rigid_body_count == b.asset_rigid_body_count &&
         bodies(a.asset_rigid_bodies, b.asset_rigid_bodies, a.asset_rigid_body_count) &&
         a.asset_marker_count == b.asset_marker_count &&
         markers(a.asset_markers, b.asset_markers, a.asset_marker_count) &&
         a.labeled_count == b.labeled_count &&
         markers(a.labeled_markers, b.labeled_markers, a.labeled_count) &&
         a.force_plate_count == b.force_plate_count && a.device_count == b.device_count &&
         a.suffix.transmit_ticks == b.suffix.transmit_ticks &&
         a.suffix.mid_exposure_ticks == b.suffix.mid_exposure_ticks &&
         a.suffix.params == b.suffix.params &&
         std::memcmp(&a.suffix.timestamp, &b.suffix.timestamp, 8) == 0;
}

struct State {
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  std::unique_ptr<Frame> again = std::make_unique<Frame>();
  std::unique_ptr<Frame> client_frame = std::make_unique<Frame>();
  std::unique_ptr<std::uint8_t[]> out{new std::uint8_t[kMaxDatagram]};
  std::unique_ptr<NatNetClient> client;
  std::uint32_t server = 0;

  State() {
    NatNetParams p;
    p.server_address = "127.0.0.1";
    p.local_address = "127.0.0.1";
    p.command_port = 1510;
    p.data_port = 0;
    p.transport = Transport::kUnicast;
    p.multicast_group = "239.255.42.99";
    p.connect_timeout = p.connect_retry = p.keepalive_interval = p.echo_interval = 1.0;
    p.stream_timeout = 1.0;
    p.max_datagrams_per_poll = 1;
    client = std::make_unique<NatNetClient>(p);
    in_addr a{};
    inet_pton(AF_INET, "127.0.0.1", &a);
    server = a.s_addr;
  }

  /// A fresh 3.0 or 4.1 session before each input, so inputs do not depend on each other.
  void connect(Version v) {
    // The client accepts a NAT_SERVERINFO only in reply to its own NAT_CONNECT (docs/natnet.md
    // "What is accepted"): start a session first (it sends one NAT_CONNECT to 127.0.0.1:1510,
    // loopback, nobody listens).
    client->begin_connect();
    ServerInfo info;
    std::memcpy(info.application_name.data(), "Motive", 7);
    info.natnet_version = v;
    info.clock_frequency = 3312787;
    const std::size_t n = encode_server_info(info, std::span<std::uint8_t>(out.get(), 512));
    FrameTime t;
    (void)client->handle_datagram(std::span<const std::uint8_t>(out.get(), n), server, 1,
                                  *client_frame, t);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static State s;
  const std::span<const std::uint8_t> d(data, size);

  for (const Version v : kVersions) {
    const DecodeStatus st = decode_frame(d, v, *s.frame);
    const Frame& f = *s.frame;
    check(f.legacy_count >= 0 && f.legacy_count <= kMaxLegacyMarkers);
    check(f.rigid_body_count >= 0 && f.rigid_body_count <= kMaxRigidBodies);
    check(f.labeled_count >= 0 && f.labeled_count <= kMaxLabeledMarkers);
    check(f.asset_count >= 0 && f.asset_count <= kMaxAssets);
    check(f.asset_rigid_body_count >= 0 && f.asset_rigid_body_count <= kMaxAssetRigidBodies);
    check(f.asset_marker_count >= 0 && f.asset_marker_count <= kMaxAssetMarkers);
    check(f.force_plate_count >= 0 && f.force_plate_count <= kMaxAnalogDevices);
    check(f.device_count >= 0 && f.device_count <= kMaxAnalogDevices);
    if (st == DecodeStatus::kOk) {
      const std::size_t n = encode_frame(f, v, std::span<std::uint8_t>(s.out.get(), kMaxDatagram));
      check(n > 0);
      check(decode_frame(std::span<const std::uint8_t>(s.out.get(), n), v, *s.again) ==
            DecodeStatus::kOk);
      check(same_frame(f, *s.again));
    }
  }

  ServerInfo info;
  if (decode_server_info(d, info) == DecodeStatus::kOk) check(info.name().size() < 256);
  EchoResponse echo;
  (void)decode_echo_response(d, echo);
  Response r;
  if (decode_response(d, r) == DecodeStatus::kOk && !r.is_value) {
    check(r.text.data() >= reinterpret_cast<const char*>(data) &&
          r.text.data() + r.text.size() < reinterpret_cast<const char*>(data + size));
  }
  ConnectRequest c;
  (void)decode_connect(d, c);
  std::uint64_t t = 0;
  (void)decode_echo_request(d, t);

  // The client: a rejected datagram must not change the frame it hands out.
  s.connect(size % 2 == 0 ? Version{3, 0, 0, 0} : Version{4, 1, 0, 0});
  s.client_frame->frame_number = -7;
  FrameTime ft;
  const bool got = s.client->handle_datagram(d, s.server, 1'000'000'000, *s.client_frame, ft);
  if (!got) check(s.client_frame->frame_number == -7);
  check(is_supported(s.client->bitstream()));
  return 0;
}
