#include "io/natnet/natnet_params.hpp"

#include <Eigen/LU>
#include <stdexcept>
#include <string_view>

#include "io/endpoint.hpp"

namespace dartcatch::io::natnet {
namespace {

std::string ipv4(const ConfigNode& node, std::string_view key, bool multicast) {
  std::string s = node.text(key);
  try {
    (void)(multicast ? parse_ipv4_multicast(s) : parse_ipv4(s));
  } catch (const std::invalid_argument& e) {
    throw node.error(key, e.what());
  }
  return s;
}

/// One row of R: robot axis ← ±(Motive axis).
void axis_row(const ConfigNode& node, std::string_view key, int row, Matrix3& r) {
  const std::string a = node.choice(key, {"x", "-x", "y", "-y", "z", "-z"});
  const double sign = a[0] == '-' ? -1.0 : 1.0;
  const int col = a.back() - 'x';
  r.row(row).setZero();
  r(row, col) = sign;
}

}  // namespace

NatNetParams parse_natnet_params(const ConfigNode& node) {
  NatNetParams p;
  p.server_address = ipv4(node, "server", false);
  p.local_address = ipv4(node, "local_interface", false);
  p.command_port = static_cast<std::uint16_t>(node.integer("command_port", 1, 65535));
  p.data_port = static_cast<std::uint16_t>(node.integer("data_port", 1, 65535));
  p.transport = node.choice("transport", {"unicast", "multicast"}) == "unicast"
                    ? Transport::kUnicast
                    : Transport::kMulticast;
  p.multicast_group = ipv4(node, "multicast_group", true);
  const std::string v = node.choice("bitstream", {"server", "3.0", "3.1", "4.0", "4.1"});
  if (v != "server") {
    p.bitstream.major = static_cast<std::uint8_t>(v[0] - '0');
    p.bitstream.minor = static_cast<std::uint8_t>(v[2] - '0');
  }
  const ConfigNode t = node.child("timeouts");
  p.connect_timeout = t.number("connect", 0.01, 600.0, "s");
  p.connect_retry = t.number("connect_retry", 0.01, 60.0, "s");
  p.keepalive_interval = t.number("keepalive_interval", 0.01, 60.0, "s");
  p.echo_interval = t.number("echo_interval", 0.01, 60.0, "s");
  p.stream_timeout = t.number("stream", 0.01, 600.0, "s");
  t.reject_unknown_keys();
  p.max_datagrams_per_poll = static_cast<int>(node.integer("max_datagrams_per_poll", 1, 100000));

  const ConfigNode c = node.child("coordinates");
  axis_row(c, "robot_x", 0, p.coordinates.rotation);
  axis_row(c, "robot_y", 1, p.coordinates.rotation);
  axis_row(c, "robot_z", 2, p.coordinates.rotation);
  const Matrix3& r = p.coordinates.rotation;
  if ((r.cwiseAbs().colwise().sum().array() != 1.0).any()) {
    throw c.error("robot_z", "robot_x, robot_y and robot_z must each name a different Motive axis");
  }
  if (r.determinant() < 0.0) {
    throw c.error("robot_z", "the axis mapping is a mirror image (det = −1); flip one sign");
  }
  p.coordinates.offset = c.vector<3>("offset", -100.0, 100.0, "m");
  p.coordinates.scale = c.number("scale", 1e-6, 1e3, "m per Motive unit");
  c.reject_unknown_keys();
  node.reject_unknown_keys();
  return p;
}

int to_camera_frame(const Frame& frame, const FrameTime& time, const CoordinateMapping& mapping,
                    CameraFrame& out) {
  out.clear();
  out.frame_number = frame.frame_number;
  out.capture_time_ns = time.capture_ns;
  out.arrival_time_ns = time.arrival_ns;
  int dropped = 0;
  for (int i = 0; i < frame.labeled_count; ++i) {
    const Marker& m = frame.labeled_markers[static_cast<std::size_t>(i)];
    RawMarker r;
    r.position = mapping.apply(m.position);
    r.size = mapping.scale * static_cast<double>(m.size);
    r.residual = mapping.scale * static_cast<double>(m.residual);
    r.id = m.id;
    r.flags = kMarkerHasSize | kMarkerHasResidual | kMarkerHasId;
    if ((m.params & (kMarkerOccluded | kMarkerModelSolved)) != 0) {
      r.flags |= dartcatch::kMarkerOccluded;
    }
    if (!out.add(r)) ++dropped;
  }
  return dropped;
}

}  // namespace dartcatch::io::natnet
