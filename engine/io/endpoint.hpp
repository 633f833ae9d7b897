#pragma once
// Network addresses as the configuration and the command lines give them: an IPv4 dotted quad,
// optionally with ":PORT". The one parser of natnet.yaml, drives.yaml, the CLI's --camera /
// --drives and the window's connection settings. IPv4 only and no name resolution: the NatNet
// client and the drive bus compare the sender's address of every datagram with the configured
// one, so a host name would need a resolver on the real-time path (docs/natnet.md).
// Not real-time: parses once at configuration, throws std::invalid_argument with a sentence that
// names the text and what is wrong with it.

#include <cstdint>
#include <string>
#include <string_view>

namespace dartcatch::io {

/// An IPv4 dotted quad "a.b.c.d" (each 0–255, no leading zeros, no spaces) → the address in
/// network byte order. Throws std::invalid_argument ("'x' is not an IPv4 address …").
[[nodiscard]] std::uint32_t parse_ipv4(std::string_view text);
/// As parse_ipv4, and the address must be a multicast group (224.0.0.0/4).
[[nodiscard]] std::uint32_t parse_ipv4_multicast(std::string_view text);
/// True if `text` is an IPv4 multicast group (224.0.0.0/4).
[[nodiscard]] bool is_ipv4_multicast(std::string_view text) noexcept;

/// An IPv4 address and a UDP port.
struct Endpoint {
  std::string host;        ///< IPv4 dotted quad, as given (split_host_port: unchecked)
  std::uint16_t port = 0;  ///< 1–65535
  [[nodiscard]] std::string text() const { return host + ":" + std::to_string(port); }
};

/// "HOST" or "HOST:PORT", surrounding white space ignored; HOST as parse_ipv4, PORT 1–65535
/// (without ":PORT" the port is `default_port`). Throws std::invalid_argument naming the part
/// that is wrong ("port '0' is not in 1–65535", "'localhost' is not an IPv4 address …").
[[nodiscard]] Endpoint parse_endpoint(std::string_view text, std::uint16_t default_port);
/// The same split and port check, the host only checked to be non-empty: for the one place that
/// resolves host names (natnet-dump, a diagnostic tool run by hand).
[[nodiscard]] Endpoint split_host_port(std::string_view text, std::uint16_t default_port);

}  // namespace dartcatch::io
