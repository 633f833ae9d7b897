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

// ---- decoding -------------------------------------------------------------------------------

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

// ---- encoding -------------------------------------------------------------------------------

void write_header(ByteWriter& w, MessageId id) {
  w.write(static_cast<std::uint16_t>(id));
  w.write<std::uint16_t>(0);  // patched by finish()
}

std::size_t finish(ByteWriter& w) {
  if (!w.ok() || w.size() < kHeaderSize || w.size() - kHeaderSize > kMaxPayload) return 0;
  w.patch<std::uint16_t>(2, static_cast<std::uint16_t>(w.size() - kHeaderSize));
  return w.ok() ? w.size() : 0;
}

/// Writes a section's count and (4.1+) a placeholder byte count; returns the placeholder offset.
std::size_t begin_section(ByteWriter& w, bool sized, int n) {
  w.write<std::int32_t>(n);
  const std::size_t at = w.size();
  if (sized) w.write<std::int32_t>(0);
  return at;
}

void end_section(ByteWriter& w, bool sized, std::size_t at) {
  if (sized) w.patch<std::int32_t>(at, static_cast<std::int32_t>(w.size() - at - 4));
}

void write_vec3(ByteWriter& w, const std::array<float, 3>& v) {
  for (float x : v) w.write(x);
}

void write_rigid_body(ByteWriter& w, const RigidBody& rb) {
  w.write(rb.id);
  write_vec3(w, rb.position);
  for (float q : rb.rotation) w.write(q);
  w.write(rb.mean_error);
  w.write(rb.params);
}

void write_marker(ByteWriter& w, const Marker& m) {
  w.write(m.id);
  write_vec3(w, m.position);
  w.write(m.size);
  w.write(m.params);
  w.write(m.residual);
}

void write_analog(ByteWriter& w, bool sized, const std::array<AnalogDevice, kMaxAnalogDevices>& d,
                  int count) {
  const int n = std::clamp(count, 0, kMaxAnalogDevices);
  const std::size_t at = begin_section(w, sized, n);
  for (int i = 0; i < n && w.ok(); ++i) {
    const AnalogDevice& a = d[static_cast<std::size_t>(i)];
    w.write(a.id);
    w.write<std::int32_t>(std::max(a.channels, 0));
    for (int c = 0; c < a.channels && w.ok(); ++c) {
      w.write<std::int32_t>(std::max(a.frames, 0));
      w.write_zeros(static_cast<std::size_t>(std::max(a.frames, 0)) * 4u);
    }
  }
  end_section(w, sized, at);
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

std::size_t encode_frame(const Frame& f, Version version, std::span<std::uint8_t> out) {
  if (!is_supported(version)) return 0;
  const bool sized = has_section_sizes(version);
  ByteWriter w(out);
  write_header(w, MessageId::kFrameOfData);
  w.write(f.frame_number);
  end_section(w, sized, begin_section(w, sized, 0));  // marker sets: none (see docs/natnet.md)

  const int legacy = std::clamp(f.legacy_count, 0, kMaxLegacyMarkers);
  std::size_t at = begin_section(w, sized, legacy);
  for (int i = 0; i < legacy; ++i) write_vec3(w, f.legacy_markers[static_cast<std::size_t>(i)]);
  end_section(w, sized, at);

  const int bodies = std::clamp(f.rigid_body_count, 0, kMaxRigidBodies);
  at = begin_section(w, sized, bodies);
  for (int i = 0; i < bodies; ++i) write_rigid_body(w, f.rigid_bodies[static_cast<std::size_t>(i)]);
  end_section(w, sized, at);

  end_section(w, sized, begin_section(w, sized, 0));  // skeletons: none

  if (sized) {
    const int assets = std::clamp(f.asset_count, 0, kMaxAssets);
    at = begin_section(w, sized, assets);
    int rb = 0;
    int mk = 0;
    for (int i = 0; i < assets && w.ok(); ++i) {
      const Asset& a = f.assets[static_cast<std::size_t>(i)];
      const int nrb = std::clamp(a.rigid_bodies, 0, kMaxAssetRigidBodies - rb);
      const int nmk = std::clamp(a.markers, 0, kMaxAssetMarkers - mk);
      w.write(a.id);
      w.write<std::int32_t>(nrb);
      for (int k = 0; k < nrb; ++k) {
        write_rigid_body(w, f.asset_rigid_bodies[static_cast<std::size_t>(rb++)]);
      }
      w.write<std::int32_t>(nmk);
      for (int k = 0; k < nmk; ++k)
        write_marker(w, f.asset_markers[static_cast<std::size_t>(mk++)]);
    }
    end_section(w, sized, at);
  }

  const int labeled = std::clamp(f.labeled_count, 0, kMaxLabeledMarkers);
  at = begin_section(w, sized, labeled);
  for (int i = 0; i < labeled; ++i) write_marker(w, f.labeled_markers[static_cast<std::size_t>(i)]);
  end_section(w, sized, at);

  write_analog(w, sized, f.force_plates, f.force_plate_count);
  write_analog(w, sized, f.devices, f.device_count);

  const FrameSuffix& x = f.suffix;
  w.write(x.timecode);
  w.write(x.timecode_sub);
  w.write(x.timestamp);
  w.write(x.mid_exposure_ticks);
  w.write(x.data_received_ticks);
  w.write(x.transmit_ticks);
  if (sized) {
    w.write(x.precision_seconds);
    w.write(x.precision_fraction);
  }
  w.write(x.params);
  w.write<std::int32_t>(0);  // end-of-data tag
  return finish(w);
}

std::size_t encode_server_info(const ServerInfo& info, std::span<std::uint8_t> out) {
  ByteWriter w(out);
  write_header(w, MessageId::kServerInfo);
  w.write_fixed_string(info.name(), 256);
  for (const Version* v : {&info.application_version, &info.natnet_version}) {
    w.write(v->major);
    w.write(v->minor);
    w.write(v->build);
    w.write(v->revision);
  }
  if (info.natnet_version.major >= 3) {
    w.write(info.clock_frequency);
    w.write(info.data_port);
    w.write<std::uint8_t>(info.multicast ? 1 : 0);
    w.write_bytes(info.multicast_group.data(), 4);
  }
  return finish(w);
}

std::size_t encode_echo_response(const EchoResponse& echo, std::span<std::uint8_t> out) {
  ByteWriter w(out);
  write_header(w, MessageId::kEchoResponse);
  w.write(echo.echoed);
  w.write(echo.server_ticks);
  return finish(w);
}

std::size_t encode_response_value(std::uint32_t value, std::span<std::uint8_t> out) {
  ByteWriter w(out);
  write_header(w, MessageId::kResponse);
  w.write(value);
  return finish(w);
}

std::size_t encode_response_text(std::string_view text, std::span<std::uint8_t> out) {
  // A 3-character text plus NUL would be 4 bytes, which reads back as a value (§3.3): pad.
  ByteWriter w(out);
  write_header(w, MessageId::kResponse);
  w.write_cstring(text);
  if (w.size() - kHeaderSize == 4) w.write<std::uint8_t>(0);
  return finish(w);
}

std::size_t encode_connect(std::string_view client_name, Version requested,
                           std::span<std::uint8_t> out) {
  ByteWriter w(out);
  write_header(w, MessageId::kConnect);
  w.write_fixed_string(client_name, 256);
  // sSender.Version and sSender.NatNetVersion: the protocol this client speaks.
  const Version own = requested.major >= 3 ? requested : Version{3, 0, 0, 0};
  for (int i = 0; i < 2; ++i) {
    w.write(own.major);
    w.write(own.minor);
    w.write(own.build);
    w.write(own.revision);
  }
  if (requested.major >= 4) {  // sConnectionOptions {subscribedDataOnly, BitstreamVersion[4]}
    w.write<std::uint8_t>(0);
    w.write(requested.major);
    w.write(requested.minor);
    w.write(requested.build);
    w.write(requested.revision);
    w.write_zeros(4);  // PC41's 4 slack bytes
  }
  return finish(w);
}

std::size_t encode_string_message(MessageId id, std::string_view text,
                                  std::span<std::uint8_t> out) {
  ByteWriter w(out);
  write_header(w, id);
  w.write_cstring(text);
  return finish(w);
}

std::size_t encode_empty(MessageId id, std::span<std::uint8_t> out) {
  ByteWriter w(out);
  write_header(w, id);
  return finish(w);
}

std::size_t encode_echo_request(std::uint64_t client_time, std::span<std::uint8_t> out) {
  ByteWriter w(out);
  write_header(w, MessageId::kEchoRequest);
  w.write(client_time);
  return finish(w);
}

}  // namespace dartcatch::io::natnet
