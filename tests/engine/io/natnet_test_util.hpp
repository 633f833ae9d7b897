#pragma once
// Shared helpers of the NatNet tests: files of the fuzz corpus (the real Motive captures are in
// it), seeded random frames for every version, a frame comparison that names the first
// difference, the real NatNetServer on a thread that answers like Motive and streams frames, a
// hostile peer (a UDP socket on another loopback port), and a bounded frame-receiving loop.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <random>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/clock.hpp"
#include "io/natnet/byte_io.hpp"
#include "io/natnet/client.hpp"
#include "io/natnet/codec.hpp"
#include "io/natnet/natnet_params.hpp"
#include "io/natnet/protocol.hpp"
#include "io/natnet/server.hpp"

namespace dartcatch::test::natnet {

using namespace dartcatch::io::natnet;

inline std::filesystem::path corpus_dir() {
  return std::filesystem::path(DARTCATCH_SOURCE_DIR) / "tests/fuzz/corpus/natnet";
}

inline std::vector<std::uint8_t> read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::vector<std::uint8_t> capture(const std::string& name) {
  return read_file(corpus_dir() / ("motive_" + name));
}

/// Client parameters for the loopback tests: server 127.0.0.1, ephemeral data port, short
/// timeouts so that every test ends quickly.
inline NatNetParams test_params(std::uint16_t server_port = 1510,
                                Transport transport = Transport::kUnicast,
                                std::uint16_t data_port = 0) {
  NatNetParams p;
  p.server_address = "127.0.0.1";
  p.local_address = "127.0.0.1";
  p.command_port = server_port;
  p.data_port = data_port;
  p.transport = transport;
  p.multicast_group = "239.255.42.99";
  p.connect_timeout = 1.0;
  p.connect_retry = 0.1;
  p.keepalive_interval = 0.05;
  p.echo_interval = 0.02;
  p.stream_timeout = 0.3;
  p.max_datagrams_per_poll = 64;
  return p;
}

/// A UDP port on 127.0.0.1 that was free a moment ago (multicast tests need a fixed data port).
inline std::uint16_t free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa));
  socklen_t len = sizeof(sa);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
  ::close(fd);
  return ntohs(sa.sin_port);
}

/// The versions the codec supports, as a server would announce them.
inline const std::vector<Version>& all_versions() {
  static const std::vector<Version> v = {
      {3, 0, 0, 0}, {3, 1, 0, 0}, {4, 0, 0, 0}, {4, 1, 0, 0}, {4, 2, 0, 0}};
  return v;
}

inline std::string to_string(Version v) {
  return std::to_string(v.major) + "." + std::to_string(v.minor);
}

/// A random frame whose contents are all representable in `version` (no assets or precision
/// time before 4.1; no marker sets or skeletons, which the encoder does not write).
inline void random_frame(std::mt19937& rng, Version version, Frame& f, int max_items = 12) {
  f.clear();
  std::uniform_real_distribution<float> pos(-3.0f, 3.0f);
  std::uniform_int_distribution<int> count(0, max_items);
  std::uniform_int_distribution<std::int32_t> id(-100000, 1 << 30);
  std::uniform_int_distribution<int> bits(0, 0xFF);
  auto vec = [&](std::array<float, 3>& v) {
    for (float& x : v) x = pos(rng);
  };
  auto body = [&](RigidBody& rb) {
    rb.id = id(rng);
    vec(rb.position);
    for (float& q : rb.rotation) q = pos(rng) / 3.0f;
    rb.mean_error = std::abs(pos(rng)) * 1e-4f;
    rb.params = static_cast<std::int16_t>(bits(rng) & 1);
  };
  auto marker = [&](Marker& m) {
    m.id = id(rng);
    vec(m.position);
    m.size = 0.01f + std::abs(pos(rng)) * 0.01f;
    m.params = static_cast<std::int16_t>(bits(rng));
    m.residual = std::abs(pos(rng)) * 1e-4f;
  };
  f.version = version;
  f.frame_number = id(rng);
  f.legacy_count = count(rng);
  for (int i = 0; i < f.legacy_count; ++i) vec(f.legacy_markers[static_cast<std::size_t>(i)]);
  f.rigid_body_count = count(rng);
  for (int i = 0; i < f.rigid_body_count; ++i) body(f.rigid_bodies[static_cast<std::size_t>(i)]);
  if (has_section_sizes(version)) {
    f.asset_count = std::min(count(rng), kMaxAssets);
    for (int i = 0; i < f.asset_count; ++i) {
      Asset& a = f.assets[static_cast<std::size_t>(i)];
      a.id = id(rng);
      a.rigid_bodies = std::min(count(rng) / 4, kMaxAssetRigidBodies - f.asset_rigid_body_count);
      a.markers = std::min(count(rng) / 2, kMaxAssetMarkers - f.asset_marker_count);
      for (int k = 0; k < a.rigid_bodies; ++k) {
        body(f.asset_rigid_bodies[static_cast<std::size_t>(f.asset_rigid_body_count++)]);
      }
      for (int k = 0; k < a.markers; ++k) {
        marker(f.asset_markers[static_cast<std::size_t>(f.asset_marker_count++)]);
      }
    }
  }
  f.labeled_count = count(rng);
  for (int i = 0; i < f.labeled_count; ++i) marker(f.labeled_markers[static_cast<std::size_t>(i)]);
  f.force_plate_count = count(rng) / 4;
  for (int i = 0; i < f.force_plate_count; ++i) {
    f.force_plates[static_cast<std::size_t>(i)] = {id(rng), count(rng) / 2, count(rng) / 3};
  }
  f.device_count = count(rng) / 4;
  for (int i = 0; i < f.device_count; ++i) {
    f.devices[static_cast<std::size_t>(i)] = {id(rng), count(rng) / 2, count(rng) / 3};
  }
  // Devices with zero channels report zero frames after decoding.
  for (int i = 0; i < f.force_plate_count; ++i) {
    AnalogDevice& d = f.force_plates[static_cast<std::size_t>(i)];
    if (d.channels == 0) d.frames = 0;
  }
  for (int i = 0; i < f.device_count; ++i) {
    AnalogDevice& d = f.devices[static_cast<std::size_t>(i)];
    if (d.channels == 0) d.frames = 0;
  }
  std::uniform_int_distribution<std::uint64_t> ticks(0, 1ull << 50);
  FrameSuffix& x = f.suffix;
  x.timecode = static_cast<std::uint32_t>(rng());
  x.timecode_sub = static_cast<std::uint32_t>(rng());
  x.timestamp = std::uniform_real_distribution<double>(0.0, 1e5)(rng);
  x.mid_exposure_ticks = ticks(rng);
  x.data_received_ticks = x.mid_exposure_ticks + ticks(rng) % 100000;
  x.transmit_ticks = x.data_received_ticks + ticks(rng) % 100000;
  if (has_section_sizes(version)) {
    x.precision_seconds = static_cast<std::uint32_t>(rng());
    x.precision_fraction = static_cast<std::uint32_t>(rng());
  }
  x.params = static_cast<std::int16_t>(bits(rng) & 0x0F);
}

/// "" if the frames agree in everything the wire carries, else the first difference.
inline std::string frame_difference(const Frame& a, const Frame& b) {
  std::ostringstream o;
  auto same = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof(x)) == 0; };
  auto body = [&](const RigidBody& x, const RigidBody& y) {
    return x.id == y.id && same(x.position, y.position) && same(x.rotation, y.rotation) &&
           same(x.mean_error, y.mean_error) && x.params == y.params;
  };
  auto marker = [&](const Marker& x, const Marker& y) {
    return x.id == y.id && same(x.position, y.position) && same(x.size, y.size) &&
           x.params == y.params && same(x.residual, y.residual);
  };
  auto analog = [](const AnalogDevice& x, const AnalogDevice& y) {
    return x.id == y.id && x.channels == y.channels && x.frames == y.frames;
  };
#define DC_CHECK(cond, what) \
  if (!(cond)) {             \
    o << what;               \
    return o.str();          \
  }
  DC_CHECK(a.frame_number == b.frame_number,
           "frame_number " << a.frame_number << " vs " << b.frame_number);
  DC_CHECK(a.legacy_count == b.legacy_count, "legacy_count");
  for (int i = 0; i < a.legacy_count; ++i) {
    DC_CHECK(same(a.legacy_markers[static_cast<std::size_t>(i)],
                  b.legacy_markers[static_cast<std::size_t>(i)]),
             "legacy marker " << i);
  }
  DC_CHECK(a.rigid_body_count == b.rigid_body_count, "rigid_body_count");
  for (int i = 0; i < a.rigid_body_count; ++i) {
    DC_CHECK(body(a.rigid_bodies[static_cast<std::size_t>(i)],
                  b.rigid_bodies[static_cast<std::size_t>(i)]),
             "rigid body " << i);
  }
  DC_CHECK(a.asset_count == b.asset_count, "asset_count");
  for (int i = 0; i < a.asset_count; ++i) {
    const Asset& x = a.assets[static_cast<std::size_t>(i)];
    const Asset& y = b.assets[static_cast<std::size_t>(i)];
    DC_CHECK(x.id == y.id && x.rigid_bodies == y.rigid_bodies && x.markers == y.markers,
             "asset " << i);
  }
  DC_CHECK(a.asset_rigid_body_count == b.asset_rigid_body_count, "asset_rigid_body_count");
  for (int i = 0; i < a.asset_rigid_body_count; ++i) {
    DC_CHECK(body(a.asset_rigid_bodies[static_cast<std::size_t>(i)],
                  b.asset_rigid_bodies[static_cast<std::size_t>(i)]),
             "asset rigid body " << i);
  }
  DC_CHECK(a.asset_marker_count == b.asset_marker_count, "asset_marker_count");
  for (int i = 0; i < a.asset_marker_count; ++i) {
    DC_CHECK(marker(a.asset_markers[static_cast<std::size_t>(i)],
                    b.asset_markers[static_cast<std::size_t>(i)]),
             "asset marker " << i);
  }
  DC_CHECK(a.labeled_count == b.labeled_count, "labeled_count");
  for (int i = 0; i < a.labeled_count; ++i) {
    DC_CHECK(marker(a.labeled_markers[static_cast<std::size_t>(i)],
                    b.labeled_markers[static_cast<std::size_t>(i)]),
             "labeled marker " << i);
  }
  DC_CHECK(a.force_plate_count == b.force_plate_count, "force_plate_count");
  for (int i = 0; i < a.force_plate_count; ++i) {
    DC_CHECK(analog(a.force_plates[static_cast<std::size_t>(i)],
                    b.force_plates[static_cast<std::size_t>(i)]),
             "force plate " << i);
  }
  DC_CHECK(a.device_count == b.device_count, "device_count");
  for (int i = 0; i < a.device_count; ++i) {
    DC_CHECK(analog(a.devices[static_cast<std::size_t>(i)], b.devices[static_cast<std::size_t>(i)]),
             "device " << i);
  }
  const FrameSuffix& x = a.suffix;
  const FrameSuffix& y = b.suffix;
  DC_CHECK(x.timecode == y.timecode && x.timecode_sub == y.timecode_sub, "timecode");
  DC_CHECK(same(x.timestamp, y.timestamp), "timestamp");
  DC_CHECK(x.mid_exposure_ticks == y.mid_exposure_ticks &&
               x.data_received_ticks == y.data_received_ticks &&
               x.transmit_ticks == y.transmit_ticks,
           "tick stamps");
  DC_CHECK(
      x.precision_seconds == y.precision_seconds && x.precision_fraction == y.precision_fraction,
      "precision timestamp");
  DC_CHECK(x.params == y.params, "frame params");
#undef DC_CHECK
  return "";
}

// ---- loopback server ------------------------------------------------------------------------

struct ServerOptions {
  Version version{3, 0, 0, 0};
  bool multicast = false;  ///< stream to group:data_port instead of unicast
  std::string group = "239.255.42.99";
  std::uint16_t client_data_port = 0;  ///< multicast destination port
  double rate_hz = 360.0;
  std::uint64_t frequency = 10'000'000;           ///< server ticks per second
  std::int64_t tick_offset_ns = 123'456'789'000;  ///< server clock = steady + this
  double system_latency = 0.004;                  ///< Transmit − MidExposure [s]
  double software_latency = 0.001;                ///< Transmit − DataReceived [s]
  bool answer_connect = true;
  bool allow_bitstream_change = true;
  int first_frame = 1000;
  int markers = 3;
  double max_run_time = 8.0;  ///< the thread ends by itself after this [s]
};

/// The real io::natnet::NatNetServer on 127.0.0.1 driven by its own thread on the steady clock:
/// it answers like Motive (NAT_CONNECT, echoes, keep-alives, "Bitstream,M.m") and streams
/// frames of `markers` labeled markers at rate_hz once a client connected. Stops in the
/// destructor or after max_run_time. The counters mirror the server's stats.
class LoopbackServer {
 public:
  explicit LoopbackServer(ServerOptions opt) : opt_(std::move(opt)), server_(params(opt_)) {
    thread_ = std::thread([this] { run(); });
  }
  ~LoopbackServer() {
    stop_ = true;
    thread_.join();
  }

  [[nodiscard]] std::uint16_t command_port() const { return server_.command_port(); }
  /// Server clock ticks → steady_clock ns (the truth the client's clock model estimates).
  [[nodiscard]] std::int64_t ticks_to_local_ns(std::uint64_t ticks) const {
    return server_.ticks_to_ns(ticks);
  }
  /// Sends raw bytes to the client's command socket from a socket bound to `from_ip`.
  void send_raw_from(const char* from_ip, const std::vector<std::uint8_t>& bytes) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    inet_pton(AF_INET, from_ip, &sa.sin_addr);
    (void)::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa));
    sockaddr_in to{};
    to.sin_family = AF_INET;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::uint16_t port = 0;
      server_.client_address(0, &to.sin_addr.s_addr, &port);
      to.sin_port = htons(port);
    }
    (void)::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
    ::close(fd);
  }
  /// Sends raw bytes to the client from the server's own command socket.
  void send_raw(const std::vector<std::uint8_t>& bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    (void)server_.send_to_clients(bytes);
  }
  void pause_stream(bool paused) { paused_ = paused; }

  /// One of the server's counters, read under the lock (so a reply the client has already
  /// seen is always counted).
  class Counter {
   public:
    Counter(LoopbackServer* s, std::uint64_t ServerStats::*field) : s_(s), field_(field) {}
    [[nodiscard]] int load() const {
      std::lock_guard<std::mutex> lock(s_->mutex_);
      return static_cast<int>(s_->server_.stats().*field_);
    }

   private:
    LoopbackServer* s_;
    std::uint64_t ServerStats::*field_;
  };
  Counter connects{this, &ServerStats::connects};
  Counter keepalives{this, &ServerStats::keepalives};
  Counter echoes{this, &ServerStats::echoes};
  Counter requests{this, &ServerStats::requests};
  std::atomic<int> frames_sent{0};

 private:
  static NatNetServerParams params(const ServerOptions& o) {
    NatNetServerParams p;
    p.address = "127.0.0.1";
    p.command_port = 0;
    p.transport = o.multicast ? Transport::kMulticast : Transport::kUnicast;
    p.multicast_group = o.group;
    p.data_port = o.client_data_port;
    p.bitstream = o.version;
    p.allow_bitstream_change = o.allow_bitstream_change;
    p.answer_connect = o.answer_connect;
    p.use_connect_version = false;  // the client's "Bitstream,M.m" path is what these tests see
    p.clock_frequency = o.frequency;
    p.tick_offset_ns = o.tick_offset_ns;
    p.software_latency = o.software_latency;
    p.client_timeout = 1000.0;
    return p;
  }
  void send_frame(int index) {
    Frame& f = frame_;
    f.clear();
    f.frame_number = opt_.first_frame + index;
    f.labeled_count = opt_.markers;
    for (int i = 0; i < opt_.markers; ++i) {
      Marker& m = f.labeled_markers[static_cast<std::size_t>(i)];
      m.id = (5 << 16) | (i + 1);
      m.position = {0.1f * static_cast<float>(i), 1.5f + 0.001f * static_cast<float>(index), 2.0f};
      m.size = 0.014f;
      m.params = kMarkerPointCloudSolved | kMarkerHasModel;
      m.residual = 0.0002f;
    }
    const std::int64_t now = monotonic_ns();
    f.suffix.timestamp = index / opt_.rate_hz;
    f.suffix.transmit_ticks = server_.ticks_at(now);
    f.suffix.data_received_ticks =
        server_.ticks_at(now - static_cast<std::int64_t>(opt_.software_latency * 1e9));
    f.suffix.mid_exposure_ticks =
        server_.ticks_at(now - static_cast<std::int64_t>(opt_.system_latency * 1e9));
    if (server_.publish(f) > 0) ++frames_sent;
  }
  void run() {
    const std::int64_t start = monotonic_ns();
    const auto period = static_cast<std::int64_t>(1e9 / opt_.rate_hz);
    std::int64_t next_frame = 0;
    int index = 0;
    while (!stop_ && monotonic_ns() - start < static_cast<std::int64_t>(opt_.max_run_time * 1e9)) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      std::lock_guard<std::mutex> lock(mutex_);
      while (server_.poll_commands(monotonic_ns(), 1) > 0) {
      }  // one datagram per call: echo replies carry the server clock at their handling
      const std::int64_t now = monotonic_ns();
      if (server_.client_count() > 0 && !paused_ && now >= next_frame) {
        send_frame(index++);
        next_frame = (next_frame == 0 ? now : next_frame) + period;
        if (next_frame < now) next_frame = now + period;  // no bursts after a stall
      }
    }
  }

  ServerOptions opt_;
  NatNetServer server_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> paused_{false};
  Frame frame_;
  std::thread thread_;
};

/// Polls until `n` frames arrived (or 3 s passed); checks each frame as it arrives.
template <typename Check>
int receive_frames(NatNetClient& client, int n, Check&& check) {
  auto f = std::make_unique<Frame>();
  FrameTime t;
  int got = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (got < n && std::chrono::steady_clock::now() < end) {
    const PollStatus s = client.poll(std::chrono::milliseconds(100), *f, t);
    EXPECT_NE(s, PollStatus::kSocketError) << client.stats().last_errno;
    if (s == PollStatus::kFrame) {
      check(*f, t);
      ++got;
    }
  }
  return got;
}

/// A hostile peer: a UDP socket on its own ephemeral port of `ip` (loopback only) that sends
/// whatever a test hands it.
class UdpPeer {
 public:
  explicit UdpPeer(const char* ip = "127.0.0.1") : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    inet_pton(AF_INET, ip, &sa.sin_addr);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) != 0) {
      throw std::runtime_error("UdpPeer: cannot bind");
    }
  }
  ~UdpPeer() { ::close(fd_); }
  UdpPeer(const UdpPeer&) = delete;
  UdpPeer& operator=(const UdpPeer&) = delete;
  /// Sends to 127.0.0.1:port.
  void send_to(std::uint16_t port, std::span<const std::uint8_t> bytes) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(port);
    (void)::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to),
                   sizeof(to));
  }

 private:
  int fd_;
};

/// The datagram of `f` in the layout of `v`.
inline std::vector<std::uint8_t> frame_datagram(const Frame& f, Version v) {
  std::vector<std::uint8_t> d(kMaxDatagram);
  d.resize(encode_frame(f, v, d));
  return d;
}

/// A 3.0 frame with one labeled-marker section of `count` markers and `actual` marker records.
inline std::vector<std::uint8_t> hostile_frame(std::int32_t count, int actual) {
  std::vector<std::uint8_t> d(kMaxDatagram);
  ByteWriter w(d);
  w.write<std::uint16_t>(7);
  w.write<std::uint16_t>(0);
  w.write<std::int32_t>(1);                              // frame number
  for (int s = 0; s < 4; ++s) w.write<std::int32_t>(0);  // sets, legacy, bodies, skeletons
  w.write<std::int32_t>(count);
  w.write_zeros(static_cast<std::size_t>(actual) * 26u);
  w.write<std::int32_t>(0);  // force plates
  w.write<std::int32_t>(0);  // devices
  w.write_zeros(46);
  d.resize(w.size());
  const auto n = static_cast<std::uint16_t>(std::min<std::size_t>(d.size() - 4, 65535));
  std::memcpy(d.data() + 2, &n, 2);
  return d;
}

/// A NAT_SERVERINFO as the loopback server sends it, announcing `v`.
inline std::vector<std::uint8_t> server_info_datagram(Version v,
                                                      std::uint64_t frequency = 10'000'000) {
  ServerInfo info;
  std::memcpy(info.application_name.data(), "Motive", 7);
  info.application_version = {3, 1, 0, 0};
  info.natnet_version = v;
  info.clock_frequency = frequency;
  std::vector<std::uint8_t> d(512);
  d.resize(encode_server_info(info, d));
  return d;
}

}  // namespace dartcatch::test::natnet
