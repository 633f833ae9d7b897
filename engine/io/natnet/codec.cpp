// NatNet packet decoding (docs/natnet.md): a pure function per datagram over bounds-checked
// reads; the encoding is codec_encode.cpp.

#include "io/natnet/codec.hpp"

#include <algorithm>
#include <cstring>

#include "io/natnet/byte_io.hpp"

namespace dartcatch::io::natnet {
namespace {

constexpr std::size_t kVec3Size = 12;
constexpr std::size_t kRigidBodySize = 38;    // §6.1
constexpr std::size_t kMarkerSize = 26;       // §6.2
constexpr std::size_t kSuffixSize = 46;       // §6.6, 3.0 … 4.0
constexpr std::size_t kSuffixSize41 = 54;     // §6.6, 4.1+ (precision timestamps)
constexpr std::size_t kSenderSize = 264;      // sSender: char[256] + 2 × uint8[4] (§3.1)
constexpr std::size_t kServerInfoSize = 279;  // §3.2

/// Reads an item count and checks it against what can still be in the datagram.
DecodeStatus read_count(ByteReader& r, std::size_t min_item_size, int& n) {
  const auto v = r.read<std::int32_t>();
  if (!r.ok()) return DecodeStatus::kTruncated;
  if (v < 0) return DecodeStatus::kBadCount;
  if (static_cast<std::uint64_t>(v) * min_item_size > r.remaining()) {
    return DecodeStatus::kTruncated;
  }
  n = v;
  return DecodeStatus::kOk;
}

/// A 4.1+ section: count, then byte count of the rest of the section (§5 "+S").
struct Section {
  bool sized = false;
  std::size_t end = 0;
};

DecodeStatus begin_section(ByteReader& r, bool sized, std::size_t min_item_size, int& n,
                           Section& s) {
  const auto v = r.read<std::int32_t>();
  if (!r.ok()) return DecodeStatus::kTruncated;
  if (v < 0) return DecodeStatus::kBadCount;
  s.sized = sized;
  if (sized) {
    const auto bytes = r.read<std::int32_t>();
    if (!r.ok()) return DecodeStatus::kTruncated;
    if (bytes < 0) return DecodeStatus::kBadCount;
    if (static_cast<std::size_t>(bytes) > r.remaining()) return DecodeStatus::kTruncated;
    s.end = r.offset() + static_cast<std::size_t>(bytes);
  }
  if (static_cast<std::uint64_t>(v) * min_item_size > r.remaining()) {
    return DecodeStatus::kTruncated;
  }
  n = v;
  return DecodeStatus::kOk;
}

DecodeStatus end_section(const ByteReader& r, const Section& s) {
  if (!r.ok()) return DecodeStatus::kTruncated;
  if (s.sized && r.offset() != s.end) return DecodeStatus::kSizeMismatch;
  return DecodeStatus::kOk;
}

void read_vec3(ByteReader& r, std::array<float, 3>& v) {
  for (float& x : v) x = r.read<float>();
}

void read_rigid_body(ByteReader& r, RigidBody& rb) {
  rb.id = r.read<std::int32_t>();
  read_vec3(r, rb.position);
  for (float& q : rb.rotation) q = r.read<float>();
  rb.mean_error = r.read<float>();
  rb.params = r.read<std::int16_t>();
}

void read_marker(ByteReader& r, Marker& m) {
  m.id = r.read<std::int32_t>();
  read_vec3(r, m.position);
  m.size = r.read<float>();
  m.params = r.read<std::int16_t>();
  m.residual = r.read<float>();
}

#define DC_TRY(expr)                                        \
  do {                                                      \
    const DecodeStatus dc_status_ = (expr);                 \
    if (dc_status_ != DecodeStatus::kOk) return dc_status_; \
  } while (false)

DecodeStatus read_marker_sets(ByteReader& r, bool sized, Frame& f) {
  int n = 0;
  Section s;
  DC_TRY(begin_section(r, sized, 5, n, s));  // ≥ 1-byte name + int32 count
  for (int i = 0; i < n; ++i) {
    (void)r.read_cstring();
    if (!r.ok()) return DecodeStatus::kBadString;
    int markers = 0;
    DC_TRY(read_count(r, kVec3Size, markers));
    r.skip(static_cast<std::size_t>(markers) * kVec3Size);
    f.marker_set_markers += markers;
  }
  f.marker_sets = n;
  return end_section(r, s);
}

DecodeStatus read_legacy(ByteReader& r, bool sized, Frame& f) {
  int n = 0;
  Section s;
  DC_TRY(begin_section(r, sized, kVec3Size, n, s));
  if (n > kMaxLegacyMarkers) return DecodeStatus::kTooManyItems;
  for (int i = 0; i < n; ++i) read_vec3(r, f.legacy_markers[static_cast<std::size_t>(i)]);
  f.legacy_count = n;
  return end_section(r, s);
}

DecodeStatus read_rigid_bodies(ByteReader& r, bool sized, Frame& f) {
  int n = 0;
  Section s;
  DC_TRY(begin_section(r, sized, kRigidBodySize, n, s));
  if (n > kMaxRigidBodies) return DecodeStatus::kTooManyItems;
  for (int i = 0; i < n; ++i) read_rigid_body(r, f.rigid_bodies[static_cast<std::size_t>(i)]);
  f.rigid_body_count = n;
  return end_section(r, s);
}

DecodeStatus read_skeletons(ByteReader& r, bool sized, Frame& f) {
  int n = 0;
  Section s;
  DC_TRY(begin_section(r, sized, 8, n, s));  // int32 id + int32 nRB
  for (int i = 0; i < n; ++i) {
    (void)r.read<std::int32_t>();
    int bones = 0;
    DC_TRY(read_count(r, kRigidBodySize, bones));
    r.skip(static_cast<std::size_t>(bones) * kRigidBodySize);
    f.skeleton_rigid_bodies += bones;
  }
  f.skeletons = n;
  return end_section(r, s);
}

DecodeStatus read_assets(ByteReader& r, bool sized, Frame& f) {
  int n = 0;
  Section s;
  DC_TRY(begin_section(r, sized, 12, n, s));  // id + nRB + nMarkers
  if (n > kMaxAssets) return DecodeStatus::kTooManyItems;
  for (int i = 0; i < n; ++i) {
    Asset& a = f.assets[static_cast<std::size_t>(i)];
    a.id = r.read<std::int32_t>();
    DC_TRY(read_count(r, kRigidBodySize, a.rigid_bodies));
    if (a.rigid_bodies > kMaxAssetRigidBodies - f.asset_rigid_body_count) {
      return DecodeStatus::kTooManyItems;
    }
    for (int k = 0; k < a.rigid_bodies; ++k) {
      read_rigid_body(r,
                      f.asset_rigid_bodies[static_cast<std::size_t>(f.asset_rigid_body_count++)]);
    }
    DC_TRY(read_count(r, kMarkerSize, a.markers));
    if (a.markers > kMaxAssetMarkers - f.asset_marker_count) return DecodeStatus::kTooManyItems;
    for (int k = 0; k < a.markers; ++k) {
      read_marker(r, f.asset_markers[static_cast<std::size_t>(f.asset_marker_count++)]);
    }
    if (!r.ok()) return DecodeStatus::kTruncated;
    f.asset_count = i + 1;
  }
  return end_section(r, s);
}

DecodeStatus read_labeled(ByteReader& r, bool sized, Frame& f) {
  int n = 0;
  Section s;
  DC_TRY(begin_section(r, sized, kMarkerSize, n, s));
  if (n > kMaxLabeledMarkers) return DecodeStatus::kTooManyItems;
  for (int i = 0; i < n; ++i) read_marker(r, f.labeled_markers[static_cast<std::size_t>(i)]);
  f.labeled_count = n;
  return end_section(r, s);
}

/// Force plates and devices share one layout (§5 rows 8 and 9).
DecodeStatus read_analog(ByteReader& r, bool sized,
                         std::array<AnalogDevice, kMaxAnalogDevices>& out, int& count) {
  int n = 0;
  Section s;
  DC_TRY(begin_section(r, sized, 8, n, s));  // id + nChannels
  if (n > kMaxAnalogDevices) return DecodeStatus::kTooManyItems;
  for (int i = 0; i < n; ++i) {
    AnalogDevice& d = out[static_cast<std::size_t>(i)];
    d.id = r.read<std::int32_t>();
    d.frames = 0;
    DC_TRY(read_count(r, 4, d.channels));
    for (int c = 0; c < d.channels; ++c) {
      int frames = 0;
      DC_TRY(read_count(r, 4, frames));
      r.skip(static_cast<std::size_t>(frames) * 4u);
      d.frames = std::max(d.frames, frames);
    }
    if (!r.ok()) return DecodeStatus::kTruncated;
    count = i + 1;
  }
  return end_section(r, s);
}

}  // namespace

std::string_view to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kTruncated:
      return "truncated";
    case DecodeStatus::kBadMessageId:
      return "bad_message_id";
    case DecodeStatus::kSizeMismatch:
      return "size_mismatch";
    case DecodeStatus::kTooManyItems:
      return "too_many_items";
    case DecodeStatus::kBadCount:
      return "bad_count";
    case DecodeStatus::kUnsupportedVersion:
      return "unsupported_version";
    case DecodeStatus::kBadString:
      return "bad_string";
    case DecodeStatus::kOversized:
      return "oversized";
    case DecodeStatus::kCount_:
      break;
  }
  return "unknown";
}

std::uint64_t DecodeStats::failures() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < kDecodeStatusCount; ++i) n += count[i];
  return n;
}

std::string_view ServerInfo::name() const {
  const void* nul = std::memchr(application_name.data(), 0, application_name.size());
  const std::size_t n =
      nul == nullptr
          ? application_name.size()
          : static_cast<std::size_t>(static_cast<const char*>(nul) - application_name.data());
  return {application_name.data(), n};
}

DecodeStatus decode_header(std::span<const std::uint8_t> datagram, Header& header,
                           std::span<const std::uint8_t>& payload) {
  if (datagram.size() > kMaxDatagram) return DecodeStatus::kOversized;
  ByteReader r(datagram);
  header.id = static_cast<MessageId>(r.read<std::uint16_t>());
  header.payload_size = r.read<std::uint16_t>();
  if (!r.ok() || header.payload_size > r.remaining()) return DecodeStatus::kTruncated;
  payload = datagram.subspan(kHeaderSize, header.payload_size);
  return DecodeStatus::kOk;
}

DecodeStatus decode_frame(std::span<const std::uint8_t> datagram, Version version, Frame& f) {
  Header h;
  std::span<const std::uint8_t> payload;
  DC_TRY(decode_header(datagram, h, payload));
  if (h.id != MessageId::kFrameOfData) return DecodeStatus::kBadMessageId;
  if (!is_supported(version)) return DecodeStatus::kUnsupportedVersion;
  const bool sized = has_section_sizes(version);

  // Reset only the counters: the arrays are overwritten up to the new counts.
  f.version = version;
  f.marker_sets = f.marker_set_markers = f.legacy_count = f.rigid_body_count = 0;
  f.skeletons = f.skeleton_rigid_bodies = f.asset_count = f.asset_rigid_body_count = 0;
  f.asset_marker_count = f.labeled_count = f.force_plate_count = f.device_count = 0;
  f.suffix = FrameSuffix{};

  ByteReader r(payload);
  f.frame_number = r.read<std::int32_t>();
  if (!r.ok()) return DecodeStatus::kTruncated;
  DC_TRY(read_marker_sets(r, sized, f));
  DC_TRY(read_legacy(r, sized, f));
  DC_TRY(read_rigid_bodies(r, sized, f));
  DC_TRY(read_skeletons(r, sized, f));
  if (sized) DC_TRY(read_assets(r, sized, f));  // §5 row 6: new in 4.1
  DC_TRY(read_labeled(r, sized, f));
  DC_TRY(read_analog(r, sized, f.force_plates, f.force_plate_count));
  DC_TRY(read_analog(r, sized, f.devices, f.device_count));

  // §9.1: the suffix is exactly 46 (3.0–4.0) or 54 (4.1+) bytes; this also catches a stream
  // decoded with the wrong version.
  const std::size_t suffix = sized ? kSuffixSize41 : kSuffixSize;
  if (r.remaining() < suffix) return DecodeStatus::kTruncated;
  if (r.remaining() > suffix) return DecodeStatus::kSizeMismatch;
  FrameSuffix& x = f.suffix;
  x.timecode = r.read<std::uint32_t>();
  x.timecode_sub = r.read<std::uint32_t>();
  x.timestamp = r.read<double>();
  x.mid_exposure_ticks = r.read<std::uint64_t>();
  x.data_received_ticks = r.read<std::uint64_t>();
  x.transmit_ticks = r.read<std::uint64_t>();
  if (sized) {
    x.precision_seconds = r.read<std::uint32_t>();
    x.precision_fraction = r.read<std::uint32_t>();
  }
  x.params = r.read<std::int16_t>();
  (void)r.read<std::int32_t>();  // end-of-data tag
  return r.ok() ? DecodeStatus::kOk : DecodeStatus::kTruncated;
}

DecodeStatus decode_server_info(std::span<const std::uint8_t> datagram, ServerInfo& info) {
  Header h;
  std::span<const std::uint8_t> payload;
  DC_TRY(decode_header(datagram, h, payload));
  if (h.id != MessageId::kServerInfo) return DecodeStatus::kBadMessageId;
  if (payload.size() < kSenderSize) return DecodeStatus::kTruncated;
  ByteReader r(payload);
  info = ServerInfo{};
  const std::string_view name = r.read_fixed_string(256);
  std::memcpy(info.application_name.data(), name.data(),
              std::min(name.size(), info.application_name.size() - 1));
  r.read_bytes(&info.application_version.major, 1);
  r.read_bytes(&info.application_version.minor, 1);
  r.read_bytes(&info.application_version.build, 1);
  r.read_bytes(&info.application_version.revision, 1);
  r.read_bytes(&info.natnet_version.major, 1);
  r.read_bytes(&info.natnet_version.minor, 1);
  r.read_bytes(&info.natnet_version.build, 1);
  r.read_bytes(&info.natnet_version.revision, 1);
  if (info.natnet_version.major >= 3) {  // clock and connection info, NatNet 3.0+ (§3.2)
    if (payload.size() < kServerInfoSize) return DecodeStatus::kTruncated;
    info.clock_frequency = r.read<std::uint64_t>();
    info.data_port = r.read<std::uint16_t>();
    info.multicast = r.read<std::uint8_t>() != 0;
    r.read_bytes(info.multicast_group.data(), 4);
  }
  return r.ok() ? DecodeStatus::kOk : DecodeStatus::kTruncated;
}

DecodeStatus decode_echo_response(std::span<const std::uint8_t> datagram, EchoResponse& echo) {
  Header h;
  std::span<const std::uint8_t> payload;
  DC_TRY(decode_header(datagram, h, payload));
  if (h.id != MessageId::kEchoResponse) return DecodeStatus::kBadMessageId;
  ByteReader r(payload);
  echo.echoed = r.read<std::uint64_t>();
  echo.server_ticks = r.read<std::uint64_t>();
  return r.ok() ? DecodeStatus::kOk : DecodeStatus::kTruncated;
}

DecodeStatus decode_response(std::span<const std::uint8_t> datagram, Response& response) {
  Header h;
  std::span<const std::uint8_t> payload;
  DC_TRY(decode_header(datagram, h, payload));
  if (h.id != MessageId::kResponse) return DecodeStatus::kBadMessageId;
  ByteReader r(payload);
  response = Response{};
  if (payload.size() == 4) {  // §3.3: a numeric value
    response.is_value = true;
    response.value = r.read<std::uint32_t>();
    return DecodeStatus::kOk;
  }
  response.text = r.read_cstring();
  return r.ok() ? DecodeStatus::kOk : DecodeStatus::kBadString;
}

DecodeStatus decode_connect(std::span<const std::uint8_t> datagram, ConnectRequest& request) {
  Header h;
  std::span<const std::uint8_t> payload;
  DC_TRY(decode_header(datagram, h, payload));
  if (h.id != MessageId::kConnect) return DecodeStatus::kBadMessageId;
  request = ConnectRequest{};
  if (payload.size() >= kSenderSize + 5) {  // SDK 4.x: sConnectionOptions after sSender
    ByteReader r(payload.subspan(kSenderSize + 1));
    r.read_bytes(&request.requested.major, 1);
    r.read_bytes(&request.requested.minor, 1);
    r.read_bytes(&request.requested.build, 1);
    r.read_bytes(&request.requested.revision, 1);
  }
  return DecodeStatus::kOk;
}

DecodeStatus decode_echo_request(std::span<const std::uint8_t> datagram,
                                 std::uint64_t& client_time) {
  Header h;
  std::span<const std::uint8_t> payload;
  DC_TRY(decode_header(datagram, h, payload));
  if (h.id != MessageId::kEchoRequest) return DecodeStatus::kBadMessageId;
  ByteReader r(payload);
  client_time = r.read<std::uint64_t>();
  return r.ok() ? DecodeStatus::kOk : DecodeStatus::kTruncated;
}

}  // namespace dartcatch::io::natnet
