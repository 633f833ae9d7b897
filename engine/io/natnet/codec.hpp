#pragma once
// NatNet packet decoder and encoder (shared/spec/natnet.md; docs/natnet.md).
//
// Decoding is a pure function over one datagram: bounds-checked reads (ByteReader), a
// fixed-capacity result, a [[nodiscard]] DecodeStatus naming the reason a datagram is rejected.
// A rejected datagram leaves the output in an unspecified but valid state (counts within the
// capacities); callers decode into scratch storage and publish only on kOk.
// Encoding builds the server's packets (server info, frames of every supported version, echo
// replies, responses) for the simulator's virtual cameras and the tests, and the client's
// requests. Every function here is real-time safe: no allocation, no exceptions, bounded loops.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "io/natnet/protocol.hpp"

namespace dartcatch::io::natnet {

/// The header of a datagram (§2).
struct Header {
  MessageId id{};
  std::uint16_t payload_size = 0;  ///< nDataBytes
};

/// Reads the header and checks nDataBytes against the datagram length (trailing bytes after the
/// payload are allowed, §9.6). On kOk `payload` is the payload span.
[[nodiscard]] DecodeStatus decode_header(std::span<const std::uint8_t> datagram, Header& header,
                                         std::span<const std::uint8_t>& payload);

/// Decodes a NAT_FRAMEOFDATA datagram streamed with bitstream `version` (3.0 … 4.x).
[[nodiscard]] DecodeStatus decode_frame(std::span<const std::uint8_t> datagram, Version version,
                                        Frame& frame);

/// Decodes a NAT_SERVERINFO datagram.
[[nodiscard]] DecodeStatus decode_server_info(std::span<const std::uint8_t> datagram,
                                              ServerInfo& info);

/// Decodes a NAT_ECHORESPONSE datagram (16-byte payload).
[[nodiscard]] DecodeStatus decode_echo_response(std::span<const std::uint8_t> datagram,
                                                EchoResponse& echo);

/// A NAT_RESPONSE (§3.3): a 4-byte value, or a NUL-terminated string.
struct Response {
  bool is_value = false;
  std::uint32_t value = 0;  ///< raw bits when is_value (int32 or float per command)
  std::string_view text;    ///< points into the datagram when !is_value
};
[[nodiscard]] DecodeStatus decode_response(std::span<const std::uint8_t> datagram,
                                           Response& response);

/// The client's side of a NAT_CONNECT (§3.1), as a server reads it. Every variant is accepted;
/// `requested` is the bitstream version asked for (0.0.0.0 = "the server's current").
struct ConnectRequest {
  Version requested;
};
[[nodiscard]] DecodeStatus decode_connect(std::span<const std::uint8_t> datagram,
                                          ConnectRequest& request);

/// The client timestamp of a NAT_ECHOREQUEST (8-byte payload).
[[nodiscard]] DecodeStatus decode_echo_request(std::span<const std::uint8_t> datagram,
                                               std::uint64_t& client_time);

// ---- encoders: each returns the datagram size, or 0 if `out` is too small -----------------

/// NAT_FRAMEOFDATA in the layout of `version` (3.x, 4.0 or 4.1+). Assets and precision
/// timestamps are written only for 4.1+ (they are not part of older layouts).
[[nodiscard]] std::size_t encode_frame(const Frame& frame, Version version,
                                       std::span<std::uint8_t> out);
[[nodiscard]] std::size_t encode_server_info(const ServerInfo& info, std::span<std::uint8_t> out);
[[nodiscard]] std::size_t encode_echo_response(const EchoResponse& echo,
                                               std::span<std::uint8_t> out);
[[nodiscard]] std::size_t encode_response_value(std::uint32_t value, std::span<std::uint8_t> out);
[[nodiscard]] std::size_t encode_response_text(std::string_view text, std::span<std::uint8_t> out);
/// NAT_CONNECT. For a requested major < 4 the NatNetLib 3.0 form (264-byte sSender, §3.1);
/// otherwise the SDK 4.x form with sConnectionOptions (273 bytes).
[[nodiscard]] std::size_t encode_connect(std::string_view client_name, Version requested,
                                         std::span<std::uint8_t> out);
/// Messages with a string payload: NAT_REQUEST, NAT_MESSAGESTRING.
[[nodiscard]] std::size_t encode_string_message(MessageId id, std::string_view text,
                                                std::span<std::uint8_t> out);
/// Messages with an empty payload: NAT_KEEPALIVE, NAT_REQUEST_MODELDEF, NAT_DISCONNECT, ...
[[nodiscard]] std::size_t encode_empty(MessageId id, std::span<std::uint8_t> out);
[[nodiscard]] std::size_t encode_echo_request(std::uint64_t client_time,
                                              std::span<std::uint8_t> out);

}  // namespace dartcatch::io::natnet
