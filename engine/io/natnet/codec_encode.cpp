// NatNet packet encoding (docs/natnet.md): the server's packets (server info, frames of every
// supported version, echo replies, responses) for the simulator's virtual cameras and the tests,
// and the client's requests. The decoding is codec.cpp. Real-time safe: no allocation, no
// exceptions, bounded loops.

#include <algorithm>
#include <cstring>

#include "io/natnet/byte_io.hpp"
#include "io/natnet/codec.hpp"

namespace dartcatch::io::natnet {
namespace {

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
