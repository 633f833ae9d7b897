#pragma once
// NatNet server: the simulator's virtual Motive on UDP (shared/spec/natnet.md §1, §3;
// docs/natnet.md "Server"). Parameters: resources/config/natnet_server.yaml.
//
// Two sockets, as Motive: a command socket bound to address:command_port (0 = ephemeral) that
// answers NAT_CONNECT with NAT_SERVERINFO, NAT_ECHOREQUEST with NAT_ECHORESPONSE (the server's
// tick clock), counts NAT_KEEPALIVE, answers "Bitstream,M.m" requests (NAT_RESPONSE with the
// new version, or NAT_UNRECOGNIZED_REQUEST), forgets a client on NAT_DISCONNECT or after
// client_timeout of silence; and a data socket that sends the frames to the multicast group
// (multicast) — in unicast the frames go from the command socket to each connected client, as
// Motive does. Each unicast client gets frames in its own negotiated bitstream version (asked
// for in NAT_CONNECT or by "Bitstream,M.m"); multicast streams the server's version.
//
// No thread inside: the caller drives it with poll_commands() and publish() (non-blocking).
// Both allocate nothing and never throw; they make system calls (not for the control thread).
// Times: the caller's clock in ns (the simulator's, i.e. llround(t · 1e9) of simulation time);
// server ticks = (ns + tick_offset) · clock_frequency / 1e9.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "common/camera_frame.hpp"
#include "common/config_node.hpp"
#include "io/natnet/natnet_params.hpp"
#include "io/natnet/protocol.hpp"

namespace dartcatch::io::natnet {

struct NatNetServerParams {
  std::string address = "127.0.0.1";  ///< IPv4 to bind the sockets to
  std::uint16_t command_port = 0;     ///< 0 = ephemeral (tests)
  Transport transport = Transport::kUnicast;
  std::string multicast_group = "239.255.42.99";
  std::uint16_t data_port = 1511;      ///< multicast destination port
  Version bitstream{4, 1, 0, 0};       ///< streamed until a client asks otherwise
  bool allow_bitstream_change = true;  ///< honour NAT_CONNECT / "Bitstream,M.m" requests
  bool answer_connect = true;          ///< false: ignore NAT_CONNECT (client timeout tests)
  /// Honour the version in an SDK 4.x NAT_CONNECT (false: only "Bitstream,M.m", like older
  /// servers; tests of the client's request path).
  bool use_connect_version = true;
  std::uint64_t clock_frequency = 10'000'000;  ///< server ticks per second
  std::int64_t tick_offset_ns = 0;             ///< server clock = caller's clock + this [ns]
  double software_latency = 0.001;             ///< DataReceived → Transmit [s]
  double client_timeout = 5.0;                 ///< silence after which a client is dropped [s]
  double marker_size = 0.014;                  ///< size sent for markers without one [m]
};

/// Reads resources/config/natnet_server.yaml; throws ConfigError naming file, key and range.
[[nodiscard]] NatNetServerParams parse_natnet_server_params(const ConfigNode& node);

struct ServerStats {
  std::uint64_t datagrams = 0;    ///< received on the command socket
  std::uint64_t connects = 0;     ///< NAT_CONNECT received
  std::uint64_t keepalives = 0;   ///< NAT_KEEPALIVE received
  std::uint64_t echoes = 0;       ///< NAT_ECHOREQUEST answered
  std::uint64_t requests = 0;     ///< NAT_REQUEST received
  std::uint64_t disconnects = 0;  ///< NAT_DISCONNECT received
  std::uint64_t clients_timed_out = 0;
  std::uint64_t clients_refused = 0;   ///< NAT_CONNECT while the client table was full
  std::uint64_t malformed = 0;         ///< datagrams that did not decode
  std::uint64_t frames_published = 0;  ///< publish() calls that sent at least one datagram
  std::uint64_t datagrams_sent = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t encode_errors = 0;  ///< frame too large for one datagram
};

class NatNetServer {
 public:
  static constexpr int kMaxClients = 8;

  /// Opens and binds the sockets; throws std::runtime_error with the OS's reason. `mapping` is
  /// the client's (natnet.yaml coordinates): camera frames are sent in Motive's frame,
  /// r_motive = Rᵀ (r_robot − offset) / scale.
  explicit NatNetServer(const NatNetServerParams& params, const CoordinateMapping& mapping = {});
  ~NatNetServer();
  NatNetServer(const NatNetServer&) = delete;
  NatNetServer& operator=(const NatNetServer&) = delete;

  /// Handles up to `budget` pending command datagrams without blocking; `now_ns` is the
  /// caller's clock (echo replies, client timeouts). Returns the number handled.
  int poll_commands(std::int64_t now_ns, int budget = 64);

  /// Sends `frame` (encoded per client version, or once with the server's version in
  /// multicast). Returns the number of datagrams sent.
  int publish(const Frame& frame);
  /// Builds the NatNet frame of a camera frame — labeled markers with id (or index + 1), size,
  /// residual, params (point-cloud solved; occluded flag), frame number, timestamp = capture
  /// time, MidExposure = capture, Transmit = transmit_ns, DataReceived = Transmit −
  /// software_latency (not before MidExposure), precision time (4.1+) = capture — and sends it.
  int publish(const CameraFrame& frame, std::int64_t transmit_ns);
  /// The NatNet frame publish(CameraFrame) sends (version-independent contents).
  void to_natnet_frame(const CameraFrame& in, std::int64_t transmit_ns, Frame& out) const;

  /// Sends raw bytes to every unicast client from the command socket (tests: hostile input).
  int send_to_clients(std::span<const std::uint8_t> bytes);

  [[nodiscard]] std::uint16_t command_port() const { return command_port_; }
  [[nodiscard]] std::uint16_t data_port() const { return local_data_port_; }
  [[nodiscard]] int client_count() const;
  /// Address (network byte order) and port (host order) of client slot i (< client_count()).
  void client_address(int i, std::uint32_t* ip, std::uint16_t* port) const;
  [[nodiscard]] Version client_version(int i) const;
  /// The version the server streams to multicast and announces by default.
  [[nodiscard]] Version bitstream() const { return version_; }
  [[nodiscard]] const ServerStats& stats() const { return stats_; }
  [[nodiscard]] const NatNetServerParams& params() const { return params_; }
  /// Caller's clock [ns] → server ticks.
  [[nodiscard]] std::uint64_t ticks_at(std::int64_t ns) const;
  /// Server ticks → caller's clock [ns].
  [[nodiscard]] std::int64_t ticks_to_ns(std::uint64_t ticks) const;

 private:
  struct Client {
    bool used = false;
    std::uint32_t ip = 0;    ///< network order
    std::uint16_t port = 0;  ///< network order
    Version version;
    std::int64_t last_heard_ns = 0;
  };
  void handle(std::size_t n, std::uint32_t ip, std::uint16_t port, std::int64_t now_ns);
  Client* find(std::uint32_t ip, std::uint16_t port);
  void reply(std::uint32_t ip, std::uint16_t port, std::size_t n);
  bool send(int fd, std::uint32_t ip, std::uint16_t port, const std::uint8_t* data, std::size_t n);

  NatNetServerParams params_;
  CoordinateMapping mapping_;
  Version version_;
  std::uint32_t group_ip_ = 0;  ///< network order
  int command_fd_ = -1;
  int data_fd_ = -1;
  std::uint16_t command_port_ = 0;
  std::uint16_t local_data_port_ = 0;
  std::array<Client, kMaxClients> clients_{};
  ServerStats stats_;
  std::unique_ptr<std::uint8_t[]> rx_;        ///< kMaxDatagram + 1
  std::unique_ptr<std::uint8_t[]> tx_;        ///< replies, 512
  std::unique_ptr<std::uint8_t[]> frame_tx_;  ///< frames, kMaxDatagram
  std::unique_ptr<Frame> scratch_;
};

}  // namespace dartcatch::io::natnet
