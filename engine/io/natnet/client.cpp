#include "io/natnet/client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "common/clock.hpp"
#include "common/session_log.hpp"
#include "io/endpoint.hpp"
#include "io/natnet/codec.hpp"

namespace dartcatch::io::natnet {
namespace {

constexpr std::size_t kTxSize = 512;
constexpr std::int64_t kMaxEchoAge = 5'000'000'000;  ///< echo replies older than 5 s are bogus

std::int64_t to_ns(double seconds) { return static_cast<std::int64_t>(seconds * 1e9); }

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::runtime_error("natnet: " + what + ": " + std::strerror(errno));
}

int open_udp(const std::string& what) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw_errno("cannot open the " + what + " socket");
  // Frames come in bursts at 360 Hz; a larger receive buffer rides out a late poll.
  const int rcvbuf = 1 << 20;
  (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
  return fd;
}

void bind_or_throw(int fd, std::uint32_t addr, std::uint16_t port, const std::string& what) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = addr;
  sa.sin_port = htons(port);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof(sa)) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    char ip[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &addr, ip, sizeof(ip));
    throw_errno("cannot bind the " + what + " socket to " + ip + ":" + std::to_string(port));
  }
}

std::uint16_t bound_port(int fd) {
  sockaddr_in sa{};
  socklen_t len = sizeof(sa);
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len) != 0) return 0;
  return ntohs(sa.sin_port);
}

/// "Bitstream,4.1" (or with a build number) → version; false if it is not such a reply.
bool parse_bitstream_reply(std::string_view text, Version& v) {
  constexpr std::string_view kPrefix = "Bitstream,";
  if (text.substr(0, kPrefix.size()) != kPrefix) return false;
  text.remove_prefix(kPrefix.size());
  int part[2] = {0, 0};
  int k = 0;
  bool digits = false;
  for (const char c : text) {
    if (c >= '0' && c <= '9' && k < 2) {
      part[k] = part[k] * 10 + (c - '0');
      if (part[k] > 255) return false;
      digits = true;
    } else if (c == '.' && k < 2) {
      ++k;
      if (k == 2) break;
    } else {
      break;
    }
  }
  if (!digits) return false;
  v = Version{static_cast<std::uint8_t>(part[0]), static_cast<std::uint8_t>(part[1]), 0, 0};
  return true;
}

}  // namespace

NatNetClient::NatNetClient(const NatNetParams& params)
    : params_(params),
      rx_(new std::uint8_t[kMaxDatagram + 1]),
      tx_(new std::uint8_t[kTxSize]),
      scratch_(new Frame) {
  server_ip_ = parse_ipv4(params_.server_address);
  const std::uint32_t local = parse_ipv4(params_.local_address);

  command_fd_ = open_udp("command");
  bind_or_throw(command_fd_, local, 0, "command");
  local_command_port_ = bound_port(command_fd_);

  data_fd_ = open_udp("data");
  const int one = 1;
  (void)::setsockopt(data_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  try {
    if (params_.transport == Transport::kMulticast) {
      bind_or_throw(data_fd_, htonl(INADDR_ANY), params_.data_port, "data");
      ip_mreq mreq{};
      mreq.imr_multiaddr.s_addr = parse_ipv4(params_.multicast_group);
      mreq.imr_interface.s_addr = local;
      if (::setsockopt(data_fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof(mreq)) != 0) {
        throw_errno("cannot join multicast group " + params_.multicast_group + " on " +
                    params_.local_address);
      }
      const int zero = 0;  // only the joined group, not every group on this port
      (void)::setsockopt(data_fd_, IPPROTO_IP, IP_MULTICAST_ALL, &zero, sizeof(zero));
    } else {
      bind_or_throw(data_fd_, local, params_.data_port, "data");
    }
  } catch (...) {
    if (data_fd_ >= 0) ::close(data_fd_);
    ::close(command_fd_);
    throw;
  }
  local_data_port_ = bound_port(data_fd_);
}

NatNetClient::~NatNetClient() {
  if (command_fd_ >= 0) ::close(command_fd_);
  if (data_fd_ >= 0) ::close(data_fd_);
}

bool NatNetClient::send_command(std::size_t size) {
  if (size == 0) return false;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = server_ip_;
  to.sin_port = htons(params_.command_port);
  const ssize_t n =
      ::sendto(command_fd_, tx_.get(), size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  if (n != static_cast<ssize_t>(size)) {
    ++stats_.socket_errors;
    stats_.last_errno = errno;
    return false;
  }
  return true;
}

void NatNetClient::service_timers(std::int64_t now) {
  const std::span<std::uint8_t> tx(tx_.get(), kTxSize);
  if (connected_ && params_.transport == Transport::kUnicast && now >= next_keepalive_ns_) {
    if (send_command(encode_empty(MessageId::kKeepAlive, tx))) ++stats_.keepalives_sent;
    next_keepalive_ns_ = now + to_ns(params_.keepalive_interval);
  }
  if (connected_ && clock_.frequency() != 0 && now >= next_echo_ns_) {
    const auto t0 = static_cast<std::uint64_t>(monotonic_ns());
    if (send_command(encode_echo_request(t0, tx))) {
      ++stats_.echoes_sent;
      echo_sent_[static_cast<std::size_t>(next_echo_slot_)] = t0;
      next_echo_slot_ = (next_echo_slot_ + 1) % kEchoSlots;
    }
    next_echo_ns_ = now + to_ns(params_.echo_interval);
  }
  // Stream lost (Motive restarted, network down): count it and reconnect periodically.
  if (connected_ && now - last_frame_ns_ > to_ns(params_.stream_timeout)) {
    if (!stream_lost_) ++stats_.streams_lost;
    stream_lost_ = true;
    if (now >= next_connect_ns_) {
      send_connect();
      next_connect_ns_ = now + to_ns(params_.connect_retry);
    }
  }
}

void NatNetClient::send_connect() {
  const std::span<std::uint8_t> tx(tx_.get(), kTxSize);
  if (send_command(encode_connect("Dartcatch", params_.bitstream, tx))) {
    ++stats_.connects_sent;
    connect_outstanding_ = true;
  }
}

void NatNetClient::begin_connect() {
  connected_ = false;
  reconnect_needed_ = false;
  bitstream_pending_ = false;
  request_outstanding_ = false;
  have_session_info_ = false;
  layout_failures_ = 0;
  echo_sent_.fill(0);
  sequence_.reset();
  clock_.reset();
  send_connect();
}

bool NatNetClient::from_server_port(const DatagramSource& source, MessageId id) const {
  if (source.port == params_.command_port) return true;
  if (id != MessageId::kFrameOfData) return false;  // replies come from the command port (§1)
  // Frames: in multicast from the server's address (Motive sends from its data port, [CAP]);
  // in unicast from the socket we talk to or the data port its NAT_SERVERINFO announced (§1,
  // §3.2: where Motive sends unicast frames from is not documented).
  return params_.transport == Transport::kMulticast ||
         (server_info_.data_port != 0 && source.port == server_info_.data_port);
}

void NatNetClient::refuse_version_change() {
  ++stats_.version_changes;
  connected_ = false;
  reconnect_needed_ = true;
  connect_outstanding_ = false;
}

bool NatNetClient::handle_frame(std::span<const std::uint8_t> datagram,
                                std::span<const std::uint8_t> payload, std::int64_t arrival_ns,
                                Frame& frame, FrameTime& time) {
  if (!connected_) {
    ++stats_.not_connected;
    return false;
  }
  const DecodeStatus s = decode_frame(datagram, bitstream_, *scratch_);
  stats_.decode.record(s);
  if (s == DecodeStatus::kTooManyItems) return false;  // well-formed, beyond our capacities
  if (s != DecodeStatus::kOk) {
    // The frame params sit 6 bytes before the end of the payload in every layout (§6.6, PC41).
    std::int16_t params = 0;
    if (payload.size() >= 6) std::memcpy(&params, payload.data() + payload.size() - 6, 2);
    ++layout_failures_;
    if ((params & kFrameBitstreamChanged) != 0 || layout_failures_ >= kLayoutFailures) {
      refuse_version_change();
    }
    return false;
  }
  layout_failures_ = 0;
  switch (sequence_.step({scratch_->frame_number, scratch_->suffix.timestamp, arrival_ns})) {
    case SequenceVerdict::kStale:
      ++stats_.stale_frames;
      return false;
    case SequenceVerdict::kInconsistent:
      ++stats_.inconsistent_frames;
      return false;
    case SequenceVerdict::kResync:
      ++stats_.frame_restarts;
      break;
    case SequenceVerdict::kFirst:
    case SequenceVerdict::kNext:
      stats_.missed_frames += static_cast<std::uint64_t>(sequence_.skipped());
      break;
  }
  if (&frame != scratch_.get()) frame = *scratch_;
  time = clock_.frame_time(frame.suffix, arrival_ns);
  last_frame_ns_ = arrival_ns;
  stream_lost_ = false;
  ++stats_.frames;
  return true;
}

void NatNetClient::handle_server_info(std::span<const std::uint8_t> datagram,
                                      std::int64_t arrival_ns) {
  ServerInfo info;
  const DecodeStatus s = decode_server_info(datagram, info);
  stats_.decode.record(s);
  if (s != DecodeStatus::kOk) return;
  if (!is_supported(info.natnet_version)) {
    stats_.decode.record(DecodeStatus::kUnsupportedVersion);
    return;
  }
  if (!connect_outstanding_) {
    ++stats_.unsolicited_replies;
    return;
  }
  connect_outstanding_ = false;
  ++stats_.server_infos;
  if (have_session_info_ && !(info.natnet_version == server_info_.natnet_version)) {
    // A reconnect after a lost stream found another version: only a fresh connect() may
    // choose one (the frames in flight and the clock belong to the old session).
    refuse_version_change();
    return;
  }
  server_info_ = info;
  clock_.set_frequency(info.clock_frequency);
  if (!have_session_info_) {
    have_session_info_ = true;
    bitstream_ = info.natnet_version;
    bitstream_pending_ = params_.transport == Transport::kUnicast && params_.bitstream.major != 0 &&
                         !(Version{params_.bitstream.major, params_.bitstream.minor, 0, 0} ==
                           Version{bitstream_.major, bitstream_.minor, 0, 0});
  }
  if (!connected_) {
    connected_ = true;
    last_frame_ns_ = arrival_ns;
    next_keepalive_ns_ = arrival_ns;
    next_echo_ns_ = arrival_ns;
    stream_lost_ = false;
  }
}

void NatNetClient::handle_echo(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns) {
  EchoResponse e;
  const DecodeStatus s = decode_echo_response(datagram, e);
  stats_.decode.record(s);
  if (s != DecodeStatus::kOk) return;
  // Only a reply that echoes the send time of one of our outstanding requests (each once).
  std::uint64_t* slot = nullptr;
  for (std::uint64_t& sent : echo_sent_) {
    if (sent != 0 && sent == e.echoed) slot = &sent;
  }
  const auto t0 = static_cast<std::int64_t>(e.echoed);
  if (slot == nullptr || e.echoed > static_cast<std::uint64_t>(INT64_MAX) || t0 > arrival_ns ||
      arrival_ns - t0 > kMaxEchoAge) {
    ++stats_.bad_echo;
    return;
  }
  *slot = 0;
  ++stats_.echoes_received;
  clock_.add_echo(t0, arrival_ns, e.server_ticks);
}

void NatNetClient::handle_response(std::span<const std::uint8_t> datagram) {
  Response r;
  const DecodeStatus s = decode_response(datagram, r);
  stats_.decode.record(s);
  if (s != DecodeStatus::kOk) return;
  if (!request_outstanding_) {
    ++stats_.unsolicited_replies;
    return;
  }
  request_outstanding_ = false;
  ++stats_.responses;
  Version v;
  if (bitstream_pending_ && !r.is_value && parse_bitstream_reply(r.text, v) && is_supported(v)) {
    bitstream_ = v;  // during connect() only: the session's version is chosen there
    bitstream_pending_ = false;
    layout_failures_ = 0;
  }
}

bool NatNetClient::handle_datagram(std::span<const std::uint8_t> datagram, std::uint32_t source_ip,
                                   std::int64_t arrival_ns, Frame& frame, FrameTime& time) {
  return handle_datagram(datagram, DatagramSource{source_ip, params_.command_port, true},
                         arrival_ns, frame, time);
}

bool NatNetClient::handle_datagram(std::span<const std::uint8_t> datagram,
                                   const DatagramSource& source, std::int64_t arrival_ns,
                                   Frame& frame, FrameTime& time) {
  ++stats_.datagrams;
  if (source.ip != server_ip_) {
    ++stats_.foreign_host;
    return false;
  }
  Header h;
  std::span<const std::uint8_t> payload;
  const DecodeStatus hs = decode_header(datagram, h, payload);
  if (hs != DecodeStatus::kOk) {
    stats_.decode.record(hs);
    return false;
  }
  if (!from_server_port(source, h.id)) {
    ++stats_.foreign_port;
    return false;
  }
  const bool reply = h.id == MessageId::kServerInfo || h.id == MessageId::kResponse ||
                     h.id == MessageId::kUnrecognizedRequest || h.id == MessageId::kEchoResponse;
  if (reply && !source.command_socket) {  // replies go to the socket the request came from
    ++stats_.unsolicited_replies;
    return false;
  }
  switch (h.id) {
    case MessageId::kFrameOfData:
      return handle_frame(datagram, payload, arrival_ns, frame, time);
    case MessageId::kServerInfo:
      handle_server_info(datagram, arrival_ns);
      return false;
    case MessageId::kEchoResponse:
      handle_echo(datagram, arrival_ns);
      return false;
    case MessageId::kResponse:
      handle_response(datagram);
      return false;
    case MessageId::kUnrecognizedRequest:
      if (!request_outstanding_) {
        ++stats_.unsolicited_replies;
        return false;
      }
      request_outstanding_ = false;
      ++stats_.message_strings;
      return false;
    case MessageId::kMessageString:
    case MessageId::kModelDef:
      ++stats_.message_strings;
      return false;
    default:
      ++stats_.unexpected_messages;
      stats_.decode.record(DecodeStatus::kBadMessageId);
      return false;
  }
}

int NatNetClient::receive(int fd, int budget, Frame& frame, FrameTime& time, bool& got_frame) {
  int used = 0;
  got_frame = false;
  while (used < budget && !got_frame) {
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t n = ::recvfrom(fd, rx_.get(), kMaxDatagram + 1, MSG_DONTWAIT | MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      ++stats_.socket_errors;
      stats_.last_errno = errno;
      return -1;
    }
    ++used;
    const std::int64_t arrival = monotonic_ns();
    const DatagramSource source{from.sin_addr.s_addr, ntohs(from.sin_port), fd == command_fd_};
    if (static_cast<std::size_t>(n) > kMaxDatagram) {  // MSG_TRUNC: the real length
      ++stats_.datagrams;
      if (source.ip != server_ip_) {
        ++stats_.foreign_host;
      } else {
        stats_.decode.record(DecodeStatus::kOversized);
      }
      continue;
    }
    got_frame =
        handle_datagram(std::span<const std::uint8_t>(rx_.get(), static_cast<std::size_t>(n)),
                        source, arrival, frame, time);
  }
  return used;
}

ConnectStatus NatNetClient::connect() {
  const std::int64_t start = monotonic_ns();
  const std::int64_t deadline = start + to_ns(params_.connect_timeout);
  const std::span<std::uint8_t> tx(tx_.get(), kTxSize);
  begin_connect();
  std::int64_t next_send = start + to_ns(params_.connect_retry);
  std::int64_t next_request = 0;
  int requests_left = 3;
  // The version is settled when connect() returns: a late "Bitstream" reply changes nothing.
  // The session log hears of it (connect() runs on the receiver thread, never per frame).
  auto settled = [this](ConnectStatus s) {
    bitstream_pending_ = false;
    request_outstanding_ = false;
    const std::string server = params_.server_address + ":" + std::to_string(params_.command_port);
    if (s == ConnectStatus::kConnected) {
      spdlog::info("NatNet: connected to {} ({} {}.{}), bitstream {}.{}, {}", server,
                   server_info_.name(), server_info_.application_version.major,
                   server_info_.application_version.minor, bitstream_.major, bitstream_.minor,
                   params_.transport == Transport::kMulticast
                       ? "multicast " + params_.multicast_group
                       : std::string("unicast"));
    } else if (s == ConnectStatus::kTimeout) {
      spdlog::warn("NatNet: no server answered at {} within {} s", server, params_.connect_timeout);
    } else {
      spdlog::warn("NatNet: socket error while connecting to {}: {}", server,
                   std::strerror(stats_.last_errno));
    }
    return s;
  };
  // Bounded: one iteration per datagram or per retry period until the deadline.
  for (int iter = 0; iter < 1'000'000; ++iter) {
    const std::int64_t now = monotonic_ns();
    if (connected_ && !bitstream_pending_) return settled(ConnectStatus::kConnected);
    if (now >= deadline) {
      return settled(connected_ ? ConnectStatus::kConnected : ConnectStatus::kTimeout);
    }
    if (!connected_ && now >= next_send) {
      send_connect();
      next_send = now + to_ns(params_.connect_retry);
    }
    if (connected_ && bitstream_pending_ && now >= next_request) {
      // The server keeps its version.
      if (requests_left-- == 0) return settled(ConnectStatus::kConnected);
      char text[32];
      std::snprintf(text, sizeof(text), "Bitstream,%d.%d", params_.bitstream.major,
                    params_.bitstream.minor);
      if (send_command(encode_string_message(MessageId::kRequest, text, tx))) {
        request_outstanding_ = true;
      }
      next_request = now + to_ns(params_.connect_retry);
    }
    const std::int64_t wake = std::min(deadline, connected_ ? next_request : next_send);
    pollfd fds[2] = {{command_fd_, POLLIN, 0}, {data_fd_, POLLIN, 0}};
    if (wait(fds, wake - now) < 0) return settled(ConnectStatus::kSocketError);
    FrameTime ignored;
    bool got = false;
    for (const pollfd& p : fds) {
      // Frames that arrive during the handshake are decoded into the scratch frame and dropped.
      if ((p.revents & POLLIN) != 0 &&
          receive(p.fd, params_.max_datagrams_per_poll, *scratch_, ignored, got) < 0) {
        return settled(ConnectStatus::kSocketError);
      }
    }
  }
  return settled(connected_ ? ConnectStatus::kConnected : ConnectStatus::kTimeout);
}

int NatNetClient::wait(::pollfd* fds, std::int64_t timeout_ns) {
  const std::int64_t t = std::max<std::int64_t>(timeout_ns, 0);
  const timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  const int r = ::ppoll(fds, 2, &ts, nullptr);
  if (r < 0) {
    if (errno == EINTR) return 0;
    ++stats_.socket_errors;
    stats_.last_errno = errno;
  }
  return r;
}

PollStatus NatNetClient::poll(std::chrono::nanoseconds timeout, Frame& frame, FrameTime& time) {
  const std::int64_t deadline = monotonic_ns() + timeout.count();
  int budget = params_.max_datagrams_per_poll;
  // Bounded: every pass either receives ≥ 1 datagram (budget), or waits until the next timer
  // or the deadline; the timers are ≥ 10 ms apart (natnet.yaml ranges).
  for (int pass = 0; pass < params_.max_datagrams_per_poll + 4096; ++pass) {
    const std::int64_t now = monotonic_ns();
    service_timers(now);
    if (now >= deadline || budget <= 0) {
      return reconnect_needed_ ? PollStatus::kReconnectNeeded : PollStatus::kTimeout;
    }
    std::int64_t wake = deadline;
    if (connected_) {
      wake = std::min(wake, next_echo_ns_);
      if (params_.transport == Transport::kUnicast) wake = std::min(wake, next_keepalive_ns_);
      if (stream_lost_) wake = std::min(wake, next_connect_ns_);
    }
    pollfd fds[2] = {{command_fd_, POLLIN, 0}, {data_fd_, POLLIN, 0}};
    if (wait(fds, wake - now) < 0) return PollStatus::kSocketError;
    const bool needed_before = reconnect_needed_;
    for (const pollfd& p : fds) {
      if ((p.revents & POLLIN) == 0) continue;
      bool got = false;
      const int used = receive(p.fd, budget, frame, time, got);
      if (used < 0) return PollStatus::kSocketError;
      budget -= used;
      if (got) return PollStatus::kFrame;
    }
    if (reconnect_needed_ && !needed_before) return PollStatus::kReconnectNeeded;
  }
  return reconnect_needed_ ? PollStatus::kReconnectNeeded : PollStatus::kTimeout;
}

}  // namespace dartcatch::io::natnet
