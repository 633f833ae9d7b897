#pragma once
// Parameters of the NatNet client (resources/config/natnet.yaml, docs/configuration.md
// "natnet.yaml") and the mapping of Motive's streaming frame to the robot frame.

#include <cstdint>
#include <string>

#include "common/camera_frame.hpp"
#include "common/config_node.hpp"
#include "common/types.hpp"
#include "io/natnet/clock.hpp"
#include "io/natnet/protocol.hpp"

namespace dartcatch::io::natnet {

enum class Transport : std::uint8_t { kUnicast, kMulticast };

/// r_robot = R · (scale · r_motive) + offset. R is a signed permutation with det(R) = +1 (a
/// proper rotation: Motive's Y-up or Z-up frame turned onto the robot's axes, never mirrored).
struct CoordinateMapping {
  Matrix3 rotation = Matrix3::Identity();
  Vec3 offset = Vec3::Zero();  ///< Motive's origin in the robot frame [m]
  double scale = 1.0;          ///< Motive length unit → m (1 for Motive's default meters)

  /// Real-time safe.
  [[nodiscard]] Vec3 apply(const std::array<float, 3>& p) const {
    return rotation * (scale * Vec3(static_cast<double>(p[0]), static_cast<double>(p[1]),
                                    static_cast<double>(p[2]))) +
           offset;
  }
};

struct NatNetParams {
  std::string server_address;  ///< IPv4 of the Motive host
  std::string local_address;   ///< IPv4 of the local interface (bind / multicast join)
  std::uint16_t command_port = 1510;
  std::uint16_t data_port = 1511;
  Transport transport = Transport::kMulticast;
  std::string multicast_group;     ///< IPv4 in 224.0.0.0/4
  Version bitstream;               ///< requested bitstream version; 0.0 = the server's own
  double connect_timeout = 0;      ///< give up the handshake after [s]
  double connect_retry = 0;        ///< resend NAT_CONNECT every [s]
  double keepalive_interval = 0;   ///< NAT_KEEPALIVE period, unicast only [s]
  double echo_interval = 0;        ///< NAT_ECHOREQUEST period for clock sync [s]
  double stream_timeout = 0;       ///< no frame for this long: stream lost [s]
  int max_datagrams_per_poll = 0;  ///< bound of one poll() call's receive loop
  CoordinateMapping coordinates;
};

/// Reads natnet.yaml; throws ConfigError naming file, key and range.
[[nodiscard]] NatNetParams parse_natnet_params(const ConfigNode& node);

/// Fills a CameraFrame from the labeled markers of a decoded frame (§6.2; with
/// NatNet 3.0+ they include the unlabeled ones, params bit 0x10), mapped to the robot frame.
/// Returns how many markers did not fit (kMaxFrameMarkers). Real-time safe.
int to_camera_frame(const Frame& frame, const FrameTime& time, const CoordinateMapping& mapping,
                    CameraFrame& out);

}  // namespace dartcatch::io::natnet
