#pragma once
// NatNet client over POSIX UDP sockets (shared/spec/natnet.md §1, §3; docs/natnet.md).
//
// Two sockets as in OptiTrack's PacketClient: a command socket (ephemeral port) that talks to
// the server's command port — NAT_CONNECT → NAT_SERVERINFO, NAT_KEEPALIVE (unicast only),
// NAT_ECHOREQUEST for the clock, and, in unicast, the frames Motive sends back to it — and a
// data socket that joins the multicast group on the data port (multicast), or binds the data
// port (unicast; servers that send unicast frames to client:data_port, §1).
//
// Lifecycle: construct (opens the sockets; throws std::runtime_error with the OS's reason), then
// connect() (blocking handshake, bounded by timeouts.connect), then poll() in a loop. poll()
// waits at most `timeout`, receives at most max_datagrams_per_poll datagrams, services the
// keep-alive / echo / reconnect timers and returns the first frame decoded. The runtime puts it
// on its own thread. poll() and handle_datagram() allocate nothing and never throw; they do
// system calls (the socket I/O) and so are not for the control thread.
//
// Every datagram that is not used is counted in ClientStats: from another host than the
// configured server, malformed (per DecodeStatus), stale (frame number not increasing), frames
// before the server info, unexpected message ids.

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>

#include "io/natnet/clock.hpp"
#include "io/natnet/natnet_params.hpp"
#include "io/natnet/protocol.hpp"

struct pollfd;  // <poll.h>

namespace dartcatch::io::natnet {

enum class ConnectStatus : std::uint8_t {
  kConnected,    ///< NAT_SERVERINFO received (and the bitstream request answered, if any)
  kTimeout,      ///< no server info within timeouts.connect
  kSocketError,  ///< a send or receive failed (see ClientStats::socket_errors, last_errno)
};

enum class PollStatus : std::uint8_t {
  kFrame,    ///< `frame` and `time` hold a new frame
  kTimeout,  ///< no frame within the timeout (or the datagram budget of one call)
  kSocketError,
};

struct ClientStats {
  std::uint64_t datagrams = 0;            ///< received, all sockets, all sources
  std::uint64_t frames = 0;               ///< frames returned
  std::uint64_t foreign_host = 0;         ///< ignored: source is not the configured server
  std::uint64_t not_connected = 0;        ///< frames before the server info (version unknown)
  std::uint64_t stale_frames = 0;         ///< frame number not above the last one (dropped)
  std::uint64_t frame_restarts = 0;       ///< frame number jumped back far: server restart
  std::uint64_t missed_frames = 0;        ///< gaps in the frame numbers
  std::uint64_t unexpected_messages = 0;  ///< ids a client does not expect
  std::uint64_t bad_echo = 0;             ///< echo replies that do not match a request
  std::uint64_t server_infos = 0;
  std::uint64_t responses = 0;
  std::uint64_t message_strings = 0;
  std::uint64_t connects_sent = 0;
  std::uint64_t keepalives_sent = 0;
  std::uint64_t echoes_sent = 0;
  std::uint64_t echoes_received = 0;
  std::uint64_t streams_lost = 0;  ///< no frame for timeouts.stream
  std::uint64_t socket_errors = 0;
  int last_errno = 0;
  DecodeStats decode;  ///< malformed datagrams, per reason
};

class NatNetClient {
 public:
  using Clock = std::chrono::steady_clock;

  explicit NatNetClient(const NatNetParams& params);
  ~NatNetClient();
  NatNetClient(const NatNetClient&) = delete;
  NatNetClient& operator=(const NatNetClient&) = delete;

  /// Handshake: sends NAT_CONNECT every timeouts.connect_retry until NAT_SERVERINFO arrives or
  /// timeouts.connect has passed; then, if a bitstream version was configured (unicast only),
  /// requests it with "Bitstream,M.m" (§3.3). Frames received meanwhile are dropped.
  [[nodiscard]] ConnectStatus connect();

  /// Waits up to `timeout` for the next frame. Never allocates or throws.
  [[nodiscard]] PollStatus poll(std::chrono::nanoseconds timeout, Frame& frame, FrameTime& time);

  /// Handles one received datagram from IPv4 `source` (network byte order) that arrived at
  /// `arrival_ns` (steady_clock). Returns true if it was a new frame, then in `frame`/`time`.
  /// Public for the tests and the fuzz target; poll() calls it.
  bool handle_datagram(std::span<const std::uint8_t> datagram, std::uint32_t source,
                       std::int64_t arrival_ns, Frame& frame, FrameTime& time);

  [[nodiscard]] bool connected() const { return connected_; }
  [[nodiscard]] const ServerInfo& server_info() const { return server_info_; }
  /// The bitstream version frames are decoded with.
  [[nodiscard]] Version bitstream() const { return bitstream_; }
  [[nodiscard]] const ClientStats& stats() const { return stats_; }
  [[nodiscard]] const ServerClock& clock() const { return clock_; }
  [[nodiscard]] const NatNetParams& params() const { return params_; }
  /// Local ports actually bound (the command socket's is ephemeral).
  [[nodiscard]] std::uint16_t local_command_port() const { return local_command_port_; }
  [[nodiscard]] std::uint16_t local_data_port() const { return local_data_port_; }

  [[nodiscard]] static std::int64_t now_ns();

 private:
  bool send_command(std::size_t size);
  void service_timers(std::int64_t now);
  /// Receives up to `budget` datagrams from fd; true (and stops) when one was a new frame.
  int receive(int fd, int budget, Frame& frame, FrameTime& time, bool& got_frame);
  bool accept_frame_number(std::int32_t n);
  /// ppoll() on both sockets; −1 on error (counted), else the number of ready sockets.
  int wait(::pollfd* fds, std::int64_t timeout_ns);

  NatNetParams params_;
  std::uint32_t server_ip_ = 0;  ///< network byte order
  int command_fd_ = -1;
  int data_fd_ = -1;
  std::uint16_t local_command_port_ = 0;
  std::uint16_t local_data_port_ = 0;
  bool connected_ = false;
  bool bitstream_pending_ = false;
  ServerInfo server_info_;
  Version bitstream_;
  ServerClock clock_;
  ClientStats stats_;
  std::int64_t next_keepalive_ns_ = 0;
  std::int64_t next_echo_ns_ = 0;
  std::int64_t next_connect_ns_ = 0;
  std::int64_t last_frame_ns_ = 0;
  bool stream_lost_ = false;
  bool have_frame_number_ = false;
  std::int32_t last_frame_number_ = 0;
  std::unique_ptr<std::uint8_t[]> rx_;  ///< receive buffer, kMaxDatagram + 1 bytes
  std::unique_ptr<std::uint8_t[]> tx_;  ///< send buffer, 512 bytes
  std::unique_ptr<Frame> scratch_;      ///< decode target; copied out only on success
};

}  // namespace dartcatch::io::natnet
