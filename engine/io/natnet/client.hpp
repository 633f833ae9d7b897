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
// Hostile peers (docs/natnet.md "What is accepted"): frames only from the server's address and,
// in unicast, one of its ports (command port, or the data port its NAT_SERVERINFO announced);
// replies (NAT_SERVERINFO, NAT_RESPONSE, NAT_UNRECOGNIZED_REQUEST, NAT_ECHORESPONSE) only from
// the server's command port, on the command socket, and only while the client's own request is
// outstanding; frames only if their number agrees with their time stamp (FrameSequence). The
// bitstream version is fixed per connect(): a server that changes it mid-stream (a solicited
// NAT_SERVERINFO with another version, or frames that stop decoding) puts the client in
// reconnect_needed() until the caller connects again.
//
// Every datagram that is not used is counted in ClientStats, by reason.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>

#include "io/natnet/clock.hpp"
#include "io/natnet/frame_sequence.hpp"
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
  /// The server changed its bitstream version mid-stream; frames are dropped (not_connected)
  /// until connect() is called again. Returned as soon as it is detected, then by every poll()
  /// instead of kTimeout (poll() still waits its timeout, so a caller unaware of it only sees
  /// the stream stop).
  kReconnectNeeded,
};

/// Where a datagram came from: IPv4 address (network byte order), UDP port (host order), and
/// the local socket it arrived on.
struct DatagramSource {
  std::uint32_t ip = 0;
  std::uint16_t port = 0;
  bool command_socket = true;  ///< false: the data socket
};

struct ClientStats {
  std::uint64_t datagrams = 0;     ///< received, all sockets, all sources
  std::uint64_t frames = 0;        ///< frames returned
  std::uint64_t foreign_host = 0;  ///< ignored: source is not the configured server
  /// Ignored: from the server's address but not from its command port (replies) or its data
  /// source ports (unicast frames: command port or the announced data port).
  std::uint64_t foreign_port = 0;
  /// Replies without an outstanding request of ours (NAT_SERVERINFO, NAT_RESPONSE,
  /// NAT_UNRECOGNIZED_REQUEST), or arriving on the data socket: ignored.
  std::uint64_t unsolicited_replies = 0;
  std::uint64_t not_connected = 0;  ///< frames before the server info or after a version change
  std::uint64_t stale_frames = 0;   ///< duplicate or reordered (not newer, consistent): dropped
  /// Frame number and time stamp disagree (e.g. number +999, time +1 period): dropped, not
  /// believed (FrameSequence)
  std::uint64_t inconsistent_frames = 0;
  std::uint64_t frame_restarts = 0;  ///< confirmed restarts of the server's sequence (resync)
  std::uint64_t missed_frames = 0;   ///< gaps in the frame numbers
  /// The server's bitstream version changed mid-stream: refused, reconnect needed
  std::uint64_t version_changes = 0;
  std::uint64_t unexpected_messages = 0;  ///< ids a client does not expect
  std::uint64_t bad_echo = 0;  ///< echo replies that do not echo one of our outstanding requests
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
  explicit NatNetClient(const NatNetParams& params);
  ~NatNetClient();
  NatNetClient(const NatNetClient&) = delete;
  NatNetClient& operator=(const NatNetClient&) = delete;

  /// Handshake: a fresh session (begin_connect()), then NAT_CONNECT every
  /// timeouts.connect_retry until NAT_SERVERINFO arrives or timeouts.connect has passed; then,
  /// if a bitstream version was configured (unicast only), requests it with "Bitstream,M.m"
  /// (§3.3). Frames received meanwhile are dropped. The only place the version is chosen.
  [[nodiscard]] ConnectStatus connect();

  /// Starts a fresh session without waiting: forgets the server info, version, frame sequence
  /// and clock, and sends one NAT_CONNECT (whose NAT_SERVERINFO handle_datagram() then
  /// accepts). connect() begins with it; the tests that feed handle_datagram() by hand use it
  /// alone, as tests/fuzz/natnet_decoder_fuzz.cpp does before each input.
  void begin_connect();

  /// Waits up to `timeout` for the next frame. Never allocates or throws.
  [[nodiscard]] PollStatus poll(std::chrono::nanoseconds timeout, Frame& frame, FrameTime& time);

  /// Handles one received datagram from `source` that arrived at `arrival_ns` (monotonic_ns()).
  /// Returns true if it was a new frame, then in `frame`/`time`. Public for the tests and the
  /// fuzz target; poll() calls it.
  bool handle_datagram(std::span<const std::uint8_t> datagram, const DatagramSource& source,
                       std::int64_t arrival_ns, Frame& frame, FrameTime& time);
  /// The same, from IPv4 `source_ip` (network byte order) at the configured command port, on
  /// the command socket.
  bool handle_datagram(std::span<const std::uint8_t> datagram, std::uint32_t source_ip,
                       std::int64_t arrival_ns, Frame& frame, FrameTime& time);

  [[nodiscard]] bool connected() const { return connected_; }
  /// The server changed its bitstream version mid-stream: call connect() again.
  [[nodiscard]] bool reconnect_needed() const { return reconnect_needed_; }
  /// Frame period in use for the time-stamp check [s] (0 = not yet known).
  [[nodiscard]] double frame_period() const { return sequence_.period(); }
  [[nodiscard]] const ServerInfo& server_info() const { return server_info_; }
  /// The bitstream version frames are decoded with.
  [[nodiscard]] Version bitstream() const { return bitstream_; }
  [[nodiscard]] const ClientStats& stats() const { return stats_; }
  [[nodiscard]] const ServerClock& clock() const { return clock_; }
  [[nodiscard]] const NatNetParams& params() const { return params_; }
  /// Local ports actually bound (the command socket's is ephemeral).
  [[nodiscard]] std::uint16_t local_command_port() const { return local_command_port_; }
  [[nodiscard]] std::uint16_t local_data_port() const { return local_data_port_; }

 private:
  static constexpr int kEchoSlots = 8;  ///< echo requests remembered for matching replies
  /// Consecutive frames from the server that do not decode in the session's layout after which
  /// the version is taken to have changed (one suffices if it carries kFrameBitstreamChanged).
  /// kTooManyItems does not count: such a frame is well-formed, only beyond our capacities.
  static constexpr int kLayoutFailures = 3;

  bool send_command(std::size_t size);
  void send_connect();
  void service_timers(std::int64_t now);
  /// Receives up to `budget` datagrams from fd; true (and stops) when one was a new frame.
  int receive(int fd, int budget, Frame& frame, FrameTime& time, bool& got_frame);
  /// From the server's address and a port it may send this message from (see ClientStats).
  [[nodiscard]] bool from_server_port(const DatagramSource& source, MessageId id) const;
  bool handle_frame(std::span<const std::uint8_t> datagram, std::span<const std::uint8_t> payload,
                    std::int64_t arrival_ns, Frame& frame, FrameTime& time);
  void handle_server_info(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns);
  void handle_echo(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns);
  void handle_response(std::span<const std::uint8_t> datagram);
  void refuse_version_change();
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
  bool reconnect_needed_ = false;
  bool connect_outstanding_ = false;  ///< NAT_CONNECT sent, no NAT_SERVERINFO yet
  bool request_outstanding_ = false;  ///< NAT_REQUEST sent, no reply yet
  bool have_session_info_ = false;    ///< a NAT_SERVERINFO was accepted since begin_connect()
  int layout_failures_ = 0;
  std::array<std::uint64_t, kEchoSlots> echo_sent_{};  ///< send times of outstanding echoes
  int next_echo_slot_ = 0;
  ServerInfo server_info_;
  Version bitstream_;
  ServerClock clock_;
  ClientStats stats_;
  std::int64_t next_keepalive_ns_ = 0;
  std::int64_t next_echo_ns_ = 0;
  std::int64_t next_connect_ns_ = 0;
  std::int64_t last_frame_ns_ = 0;
  bool stream_lost_ = false;
  FrameSequence sequence_;
  std::unique_ptr<std::uint8_t[]> rx_;  ///< receive buffer, kMaxDatagram + 1 bytes
  std::unique_ptr<std::uint8_t[]> tx_;  ///< send buffer, 512 bytes
  std::unique_ptr<Frame> scratch_;      ///< decode target; copied out only on success
};

}  // namespace dartcatch::io::natnet
