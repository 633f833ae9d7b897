// io/endpoint.hpp: the one parser of IPv4 addresses and "HOST:PORT" (natnet.yaml, drives.yaml,
// the CLI's --camera/--drives, the window's connection settings). Every refusal must say what
// is wrong with which part.

#include "io/endpoint.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace dartcatch::io {
namespace {

/// The message parse_endpoint(text, 1510) throws, or "" if it accepts.
std::string endpoint_error(const std::string& text) {
  try {
    (void)parse_endpoint(text, 1510);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string ipv4_error(const std::string& text) {
  try {
    (void)parse_ipv4(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Endpoint, Ipv4InNetworkByteOrder) {
  EXPECT_EQ(parse_ipv4("127.0.0.1"), htonl(0x7F000001u));
  EXPECT_EQ(parse_ipv4("0.0.0.0"), 0u);
  EXPECT_EQ(parse_ipv4("255.255.255.255"), 0xFFFFFFFFu);
  EXPECT_EQ(parse_ipv4("192.168.0.106"), htonl(0xC0A8006Au));
}

TEST(Endpoint, BadOctetsAreRefusedNamingTheText) {
  for (const char* bad : {"256.0.0.1", "1.2.3", "1.2.3.4.5", "1..2.3", "1.2.3.-4", "01.2.3.4",
                          "1.2.3.4 ", " 1.2.3.4", "1.2 .3.4", "", "0x7f.0.0.1"}) {
    const std::string why = ipv4_error(bad);
    EXPECT_NE(why.find("'" + std::string(bad) + "' is not an IPv4 address"), std::string::npos)
        << "'" << bad << "' → " << why;
  }
}

TEST(Endpoint, HostNamesAreRefusedWithAReason) {
  for (const char* name : {"localhost", "motive.local", "localhost:1510"}) {
    const std::string why = endpoint_error(name);
    EXPECT_NE(why.find("host names are not resolved"), std::string::npos) << name << " → " << why;
  }
  EXPECT_EQ(ipv4_error("256.1.1.1").find("host names"), std::string::npos)
      << "a bad number is not a host name";
}

TEST(Endpoint, PortIsOptionalAndDefaulted) {
  Endpoint e = parse_endpoint("10.0.0.5", 1510);
  EXPECT_EQ(e.host, "10.0.0.5");
  EXPECT_EQ(e.port, 1510);
  e = parse_endpoint("10.0.0.5:1", 1510);
  EXPECT_EQ(e.port, 1);
  e = parse_endpoint("10.0.0.5:65535", 1510);
  EXPECT_EQ(e.port, 65535);
  EXPECT_EQ(e.text(), "10.0.0.5:65535");
}

TEST(Endpoint, SurroundingSpaceIsIgnoredInnerSpaceIsNot) {
  const Endpoint e = parse_endpoint(" \t10.0.0.5:1600 \n", 1510);
  EXPECT_EQ(e.host, "10.0.0.5");
  EXPECT_EQ(e.port, 1600);
  EXPECT_NE(endpoint_error("10.0.0.5 :1600").find("not an IPv4 address"), std::string::npos);
  EXPECT_NE(endpoint_error("10.0.0.5: 1600").find("port ' 1600'"), std::string::npos);
  EXPECT_NE(endpoint_error("10.0.0.5:16 00").find("port '16 00'"), std::string::npos);
}

TEST(Endpoint, BadPortsAreRefusedNamingThePort) {
  const std::pair<const char*, const char*> bad[] = {
      {"10.0.0.5:0", "port '0' in '10.0.0.5:0' is not in 1–65535"},
      {"10.0.0.5:65536", "port '65536'"},
      {"10.0.0.5:99999999999", "port '99999999999'"},
      {"10.0.0.5:-1", "port '-1'"},
      {"10.0.0.5:+80", "port '+80'"},
      {"10.0.0.5:abc", "port 'abc'"},
      {"10.0.0.5:", "port ''"},
      {"10.0.0.5:80:80", "'10.0.0.5:80' is not an IPv4 address"},
      {":1510", "the host before ':' is missing"},
      {"", "empty: give HOST or HOST:PORT (e.g. 127.0.0.1:1510)"},
      {"   ", "empty"},
  };
  for (const auto& [text, reason] : bad) {
    const std::string why = endpoint_error(text);
    EXPECT_NE(why.find(reason), std::string::npos) << "'" << text << "' → '" << why << "'";
  }
}

TEST(Endpoint, MulticastGroupsAre224To239) {
  EXPECT_TRUE(is_ipv4_multicast("224.0.0.1"));
  EXPECT_TRUE(is_ipv4_multicast("239.255.42.99"));
  EXPECT_FALSE(is_ipv4_multicast("223.255.255.255"));
  EXPECT_FALSE(is_ipv4_multicast("240.0.0.1"));
  EXPECT_FALSE(is_ipv4_multicast("not-a-group"));
  try {
    (void)parse_ipv4_multicast("192.168.0.1");
    ADD_FAILURE() << "a unicast address was taken for a group";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'192.168.0.1' is not an IPv4 multicast group"),
              std::string::npos)
        << e.what();
  }
}

TEST(Endpoint, SplitHostPortLeavesTheHostToTheCaller) {
  const Endpoint e = split_host_port("motive.local:1600", 1510);
  EXPECT_EQ(e.host, "motive.local");
  EXPECT_EQ(e.port, 1600);
  EXPECT_THROW((void)split_host_port("motive.local:0", 1510), std::invalid_argument);
}

}  // namespace
}  // namespace dartcatch::io
