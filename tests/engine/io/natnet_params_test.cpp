// natnet.yaml: the shipped file loads into config::Config; bad values name file, key and range.

#include "io/natnet/natnet_params.hpp"

#include <gtest/gtest.h>

#include "common/config_node.hpp"
#include "support/test_config.hpp"

namespace dartcatch::io::natnet {
namespace {

std::string valid_yaml() {
  return R"(
server: 192.168.0.106
local_interface: 0.0.0.0
command_port: 1510
data_port: 1511
transport: multicast
multicast_group: 239.255.42.99
bitstream: server
timeouts: {connect: 2.0, connect_retry: 0.5, keepalive_interval: 1.0, echo_interval: 0.25, stream: 1.0}
max_datagrams_per_poll: 256
coordinates: {robot_x: x, robot_y: z, robot_z: -y, offset: [0, 0, 0], scale: 1.0}
)";
}

NatNetParams parse(const std::string& yaml) {
  return parse_natnet_params(ConfigNode::from_string(yaml, "natnet.yaml"));
}

std::string error_of(const std::string& yaml) {
  try {
    (void)parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(NatNetParams, ShippedConfig) {
  const NatNetParams& p = test::shipped_config().natnet;
  EXPECT_EQ(p.command_port, 1510);  // §1 defaults
  EXPECT_EQ(p.data_port, 1511);
  EXPECT_EQ(p.multicast_group, "239.255.42.99");
  EXPECT_EQ(p.transport, Transport::kMulticast);
  EXPECT_TRUE(p.coordinates.rotation.isIdentity());
  EXPECT_EQ(p.bitstream.major, 0);  // "server"
}

TEST(NatNetParams, ValidFile) {
  const NatNetParams p = parse(valid_yaml());
  EXPECT_EQ(p.server_address, "192.168.0.106");
  Matrix3 r;
  r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  EXPECT_TRUE(p.coordinates.rotation.isApprox(r));
  const NatNetParams q = parse(replaced(valid_yaml(), "bitstream: server", "bitstream: 4.1"));
  EXPECT_EQ(q.bitstream, (Version{4, 1, 0, 0}));
}

TEST(NatNetParams, ErrorsNameKeyAndReason) {
  const std::string y = valid_yaml();
  EXPECT_NE(error_of(replaced(y, "192.168.0.106", "motive.local")).find("'server'"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(y, "239.255.42.99", "192.168.0.1")).find("not an IPv4 multicast group"),
      std::string::npos);
  EXPECT_NE(error_of(replaced(y, "data_port: 1511", "data_port: 70000")).find("data_port"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(y, "transport: multicast", "transport: tcp")).find("transport"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(y, "robot_z: -y", "robot_z: y")).find("mirror"), std::string::npos);
  EXPECT_NE(error_of(replaced(y, "robot_z: -y", "robot_z: x")).find("different"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(y, "stream: 1.0", "stream: 0")).find("timeouts.stream"),
            std::string::npos);
  EXPECT_NE(error_of(y + "srever: 1.2.3.4\n").find("srever"), std::string::npos);
  EXPECT_EQ(error_of(y), "");
}

}  // namespace
}  // namespace dartcatch::io::natnet
