#pragma once
// NatNet wire protocol: message ids, versions and the decoded, fixed-capacity forms of the
// packets Motive sends (shared/spec/natnet.md, cited as §n; notes in docs/natnet.md).
// Every struct here is plain data of fixed size: filling or copying one is real-time safe.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace dartcatch::io::natnet {

/// Message ids (§2). Values are decimal; NAT_UNRECOGNIZED_REQUEST is 100 (0x64), [CAP].
enum class MessageId : std::uint16_t {
  kConnect = 0,
  kServerInfo = 1,
  kRequest = 2,
  kResponse = 3,
  kRequestModelDef = 4,
  kModelDef = 5,
  kRequestFrameOfData = 6,
  kFrameOfData = 7,
  kMessageString = 8,
  kDisconnect = 9,
  kKeepAlive = 10,
  kDisconnectByTimeout = 11,
  kEchoRequest = 12,
  kEchoResponse = 13,
  kDiscovery = 14,
  kUnrecognizedRequest = 100,
};

/// The 4-byte packet header (§2) and the datagram limits (§1).
inline constexpr std::size_t kHeaderSize = 4;
inline constexpr std::size_t kMaxPayload = 65535;  ///< the 16-bit nDataBytes field
inline constexpr std::size_t kMaxDatagram = kHeaderSize + kMaxPayload;

/// A NatNet (bitstream) or application version: major.minor.build.revision.
struct Version {
  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::uint8_t build = 0;
  std::uint8_t revision = 0;

  friend constexpr bool operator==(const Version&, const Version&) = default;
  /// Orders by major, then minor (build and revision never change the bitstream layout).
  [[nodiscard]] constexpr bool at_least(int maj, int min) const {
    return major > maj || (major == maj && minor >= min);
  }
};

/// The bitstream versions the decoder reads (§5): 3.x and 4.x. Everything else is rejected
/// with DecodeStatus::kUnsupportedVersion.
[[nodiscard]] constexpr bool is_supported(Version v) { return v.major == 3 || v.major == 4; }
/// Frame layout gates (§5, §6.6, §9.1): byte counts, assets and precision time from 4.1.
[[nodiscard]] constexpr bool has_section_sizes(Version v) { return v.at_least(4, 1); }

/// Why a datagram was not used. Counted per reason in DecodeStats / ClientStats.
enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kTruncated,           ///< a field or an item crosses the end of the datagram / nDataBytes
  kBadMessageId,        ///< not the message the caller expected, or an unknown id
  kSizeMismatch,        ///< a 4.1 section byte count or the frame suffix size does not match
  kTooManyItems,        ///< more items than the fixed capacities below
  kBadCount,            ///< a negative item count
  kUnsupportedVersion,  ///< bitstream version outside 3.0 … 4.x
  kBadString,           ///< a NUL-terminated string without its NUL
  kOversized,           ///< the datagram is larger than any NatNet packet can be (§1)
  kCount_,              ///< number of reasons (array size), not a status
};
inline constexpr std::size_t kDecodeStatusCount = static_cast<std::size_t>(DecodeStatus::kCount_);

[[nodiscard]] std::string_view to_string(DecodeStatus s);

/// Per-reason counters of decode results; `record()` is real-time safe.
struct DecodeStats {
  std::array<std::uint64_t, kDecodeStatusCount> count{};
  void record(DecodeStatus s) { ++count[static_cast<std::size_t>(s)]; }
  [[nodiscard]] std::uint64_t operator[](DecodeStatus s) const {
    return count[static_cast<std::size_t>(s)];
  }
  [[nodiscard]] std::uint64_t failures() const;
};

// ---- fixed capacities of one decoded frame ----------------------------------------------------
inline constexpr int kMaxLegacyMarkers = 256;
inline constexpr int kMaxRigidBodies = 64;
inline constexpr int kMaxLabeledMarkers = 256;
inline constexpr int kMaxAssets = 16;
inline constexpr int kMaxAssetRigidBodies = 64;
inline constexpr int kMaxAssetMarkers = 256;
inline constexpr int kMaxAnalogDevices = 32;  ///< force plates, and devices, each

/// Labeled-marker params bits (§6.2, NT41 `sMarker`).
enum MarkerParam : std::uint16_t {
  kMarkerOccluded = 0x01,
  kMarkerPointCloudSolved = 0x02,
  kMarkerModelSolved = 0x04,
  kMarkerHasModel = 0x08,
  kMarkerUnlabeled = 0x10,
  kMarkerActive = 0x20,
  kMarkerEstablished = 0x40,
  kMarkerMeasurement = 0x80,
};

/// Frame params bits (§6.6 and §9.2, NT41 reading).
enum FrameParam : std::uint16_t {
  kFrameRecording = 0x01,
  kFrameModelListChanged = 0x02,
  kFrameEditMode = 0x04,
  kFrameBitstreamChanged = 0x08,
};

/// Rigid body (§6.1; also the asset rigid bodies of §6.3). Motive's streaming frame and units.
struct RigidBody {
  std::int32_t id = 0;
  std::array<float, 3> position{};  ///< [m]
  std::array<float, 4> rotation{};  ///< quaternion qx, qy, qz, qw
  float mean_error = 0;             ///< mean marker error [m]
  std::int16_t params = 0;          ///< bit 0: tracked in this frame
};

/// Labeled marker (§6.2; also the asset markers of §6.3).
struct Marker {
  std::int32_t id = 0;              ///< model id << 16 | member id, or a point-cloud id
  std::array<float, 3> position{};  ///< [m]
  float size = 0;                   ///< diameter [m]
  std::int16_t params = 0;          ///< MarkerParam bits
  float residual = 0;               ///< [m] per ray (NT41; §6.2 on the units)
  [[nodiscard]] int model_id() const {
    return static_cast<int>(static_cast<std::uint32_t>(id) >> 16);
  }
  [[nodiscard]] int member_id() const { return id & 0xFFFF; }
};

/// One asset of a 4.1+ frame (§6.3): its rigid bodies and markers are the next `rigid_bodies`
/// entries of Frame::asset_rigid_bodies and the next `markers` entries of Frame::asset_markers.
struct Asset {
  std::int32_t id = 0;
  int rigid_bodies = 0;
  int markers = 0;
};

/// A force plate or device (§6.5). The samples are checked and skipped, not stored: the engine
/// does not use analog data. `frames` is the largest per-channel frame count.
struct AnalogDevice {
  std::int32_t id = 0;
  int channels = 0;
  int frames = 0;
};

/// The frame suffix (§6.6). Tick stamps are the server's high-resolution clock
/// (ServerInfo::clock_frequency ticks per second).
struct FrameSuffix {
  std::uint32_t timecode = 0;             ///< SMPTE hh:mm:ss:ff packed in bytes 3..0
  std::uint32_t timecode_sub = 0;         ///< subframe
  double timestamp = 0;                   ///< seconds since the server's software start [s]
  std::uint64_t mid_exposure_ticks = 0;   ///< CameraMidExposureTimestamp (0 = unavailable)
  std::uint64_t data_received_ticks = 0;  ///< CameraDataReceivedTimestamp
  std::uint64_t transmit_ticks = 0;       ///< TransmitTimestamp
  std::uint32_t precision_seconds = 0;    ///< 4.1+ only (PTP etc.; 0 if not present)
  std::uint32_t precision_fraction = 0;   ///< 4.1+ only
  std::int16_t params = 0;                ///< FrameParam bits
};

/// A decoded NAT_FRAMEOFDATA (§5). Sections keep their wire order; marker sets are checked but
/// only counted (in Motive they duplicate the labeled markers, §6.4).
struct Frame {
  Version version;  ///< the bitstream version it was decoded with
  std::int32_t frame_number = 0;
  int marker_sets = 0;         ///< number of marker sets
  int marker_set_markers = 0;  ///< markers over all marker sets
  int legacy_count = 0;
  std::array<std::array<float, 3>, kMaxLegacyMarkers> legacy_markers{};  ///< "other" markers [m]
  int rigid_body_count = 0;
  std::array<RigidBody, kMaxRigidBodies> rigid_bodies{};
  int skeletons = 0;              ///< skeletons (checked, counted)
  int skeleton_rigid_bodies = 0;  ///< their bones over all skeletons
  int asset_count = 0;
  std::array<Asset, kMaxAssets> assets{};
  int asset_rigid_body_count = 0;
  std::array<RigidBody, kMaxAssetRigidBodies> asset_rigid_bodies{};
  int asset_marker_count = 0;
  std::array<Marker, kMaxAssetMarkers> asset_markers{};
  int labeled_count = 0;
  std::array<Marker, kMaxLabeledMarkers> labeled_markers{};
  int force_plate_count = 0;
  std::array<AnalogDevice, kMaxAnalogDevices> force_plates{};
  int device_count = 0;
  std::array<AnalogDevice, kMaxAnalogDevices> devices{};
  FrameSuffix suffix;

  void clear() { *this = Frame{}; }
};

/// NAT_SERVERINFO (§3.2).
struct ServerInfo {
  std::array<char, 256> application_name{};  ///< NUL-terminated ("Motive")
  Version application_version;
  Version natnet_version;                         ///< the bitstream version the server streams
  std::uint64_t clock_frequency = 0;              ///< ticks per second (NatNet ≥ 3.0; else 0)
  std::uint16_t data_port = 0;                    ///< (NatNet ≥ 3.0)
  bool multicast = false;                         ///< (NatNet ≥ 3.0)
  std::array<std::uint8_t, 4> multicast_group{};  ///< network byte order (NatNet ≥ 3.0)

  [[nodiscard]] std::string_view name() const;
};

/// NAT_ECHORESPONSE (§2): the client's echoed time and the server's tick clock at the reply.
struct EchoResponse {
  std::uint64_t echoed = 0;
  std::uint64_t server_ticks = 0;
};

}  // namespace dartcatch::io::natnet
