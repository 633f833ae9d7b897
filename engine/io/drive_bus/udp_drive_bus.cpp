#include "io/drive_bus/udp_drive_bus.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <random>
#include <stdexcept>
#include <string>

#include "common/clock.hpp"
#include "io/endpoint.hpp"

namespace dartcatch::io {
namespace {

std::string ip_text(std::uint32_t address) {
  char ip[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &address, ip, sizeof(ip));
  return ip;
}

/// Waits up to `ns` for the socket to become readable (ppoll; no allocation).
bool wait_readable(int fd, std::int64_t ns) {
  if (ns <= 0) return false;
  pollfd p{fd, POLLIN, 0};
  timespec t{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  return ::ppoll(&p, 1, &t, nullptr) > 0 && (p.revents & POLLIN) != 0;
}

sockaddr_in address_of(std::uint32_t ip, std::uint16_t port_host_order) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = ip;
  a.sin_port = htons(port_host_order);
  return a;
}

constexpr int kMaxDatagramsPerCall = 64;  // bound of one drain loop

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

/// A random session id, never 0 (64 bits from std::random_device).
std::uint64_t random_session() {
  std::random_device rd;
  std::uint64_t id = 0;
  while (id == 0) id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  return id;
}

}  // namespace

UdpSocket::UdpSocket(std::uint32_t address, std::uint16_t port, const char* what) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    throw std::runtime_error(std::string("drive bus: cannot open the ") + what +
                             " socket: " + std::strerror(errno));
  }
  const sockaddr_in a = address_of(address, port);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    const int e = errno;
    ::close(fd_);
    throw std::runtime_error(std::string("drive bus: cannot bind the ") + what + " socket to " +
                             ip_text(address) + ":" + std::to_string(port) + ": " +
                             std::strerror(e));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof(bound);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

// --------------------------------------------------------------------------------------------
// Engine end

UdpDriveBus::UdpDriveBus(const DriveBusParams& params)
    : params_(params),
      peer_ip_(parse_ipv4(params.peer_host)),
      socket_(parse_ipv4(params.local_host), params.local_port, "drive bus"),
      session_(random_session()) {
  stats_.sessions = 1;
}

bool UdpDriveBus::wait(double timeout_s) const {
  return wait_readable(socket_.fd(), to_ns(timeout_s));
}

bool UdpDriveBus::drain() {
  bool got = false;
  // After kTimeout the next feedback of this session is the new sequence reference: a peer that
  // lost more than sequence_window datagrams while this end was silent is heard again.
  bool rebase = !have_feedback_ || timed_out_;
  for (int i = 0; i < kMaxDatagramsPerCall; ++i) {
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t n = ::recvfrom(socket_.fd(), rx_buf_, sizeof(rx_buf_), MSG_DONTWAIT | MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        ++stats_.socket_errors;  // e.g. ECONNREFUSED after an ICMP port unreachable
        stats_.last_errno = errno;
        continue;
      }
      break;
    }
    ++stats_.received;
    if (from.sin_addr.s_addr != peer_ip_ || ntohs(from.sin_port) != params_.peer_port) {
      ++stats_.foreign_host;
      continue;
    }
    BusHeader h;
    cia402::TxArray tx;
    const auto size = static_cast<std::size_t>(n);
    if (size > kFeedbackSize || decode_feedback({rx_buf_, size}, h, tx) != WireStatus::kOk) {
      ++stats_.malformed;
      continue;
    }
    if (h.session != session_) {  // a reply to an earlier engine, or forged
      ++stats_.foreign_session;
      continue;
    }
    const SequenceVerdict v =
        have_feedback_ ? judge_sequence(h.sequence, last_header_.sequence, params_.sequence_window)
                       : SequenceVerdict::kNext;
    if (rebase) {
      if (v != SequenceVerdict::kNext) ++stats_.resyncs;
    } else if (v == SequenceVerdict::kOld) {
      ++stats_.old_sequence;
      continue;
    } else if (v == SequenceVerdict::kJump) {
      ++stats_.sequence_jumps;
      continue;
    } else {
      stats_.sequence_gaps += h.sequence - last_header_.sequence - 1u;
    }
    if (got) ++stats_.superseded;
    have_feedback_ = true;
    rebase = false;
    last_header_ = h;
    last_tx_ = tx;
    got = true;
  }
  return got;
}

BusStatus UdpDriveBus::exchange(const cia402::RxArray& rx, cia402::TxArray& tx) {
  ++stats_.cycles;
  ++cycle_;
  bool send_failed = false;
  BusHeader h;
  h.session = session_;
  h.sequence = ++sequence_;
  h.ack = have_feedback_ ? last_header_.sequence : 0u;
  h.cycle = cycle_;
  const std::size_t size = encode_command(h, rx, {tx_buf_, sizeof(tx_buf_)});
  const sockaddr_in to = address_of(peer_ip_, params_.peer_port);
  if (::sendto(socket_.fd(), tx_buf_, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to),
               sizeof(to)) == static_cast<ssize_t>(size)) {
    ++stats_.sent;
  } else {
    ++stats_.socket_errors;
    stats_.last_errno = errno;
    send_failed = true;
  }

  bool got = drain();
  if (params_.reply_wait > 0.0 && !send_failed) {
    // Optional lockstep over UDP: wait (bounded) for the reply to this very command.
    const std::int64_t deadline = monotonic_ns() + to_ns(params_.reply_wait);
    while (!(have_feedback_ && last_header_.ack == sequence_)) {
      if (!wait_readable(socket_.fd(), deadline - monotonic_ns())) break;
      got = drain() || got;
    }
  }

  tx = last_tx_;
  if (got) {
    ++stats_.accepted;
    missing_ = 0;
    timed_out_ = false;
    return send_failed ? BusStatus::kSocketError : BusStatus::kOk;
  }
  ++stats_.missing;
  if (missing_ < params_.timeout_cycles) ++missing_;
  if (!have_feedback_ || missing_ >= params_.timeout_cycles) {
    if (!timed_out_) ++stats_.timeouts;
    timed_out_ = true;
  }
  if (send_failed) return BusStatus::kSocketError;
  return timed_out_ ? BusStatus::kTimeout : BusStatus::kStale;
}

// --------------------------------------------------------------------------------------------
// Simulator end

UdpDrivePeer::UdpDrivePeer(const DriveBusParams& params, int port)
    : params_(params),
      engine_ip_(parse_ipv4(params.local_host)),
      timeout_ns_(to_ns(params.session_timeout)),
      socket_(parse_ipv4(params.peer_host),
              port >= 0 ? static_cast<std::uint16_t>(port) : params.peer_port, "drive peer") {}

std::uint16_t UdpDrivePeer::engine_port() const { return ntohs(sender_port_); }

bool UdpDrivePeer::wait(double timeout_s) const {
  return wait_readable(socket_.fd(), to_ns(timeout_s));
}

bool UdpDrivePeer::receive(cia402::RxArray& rx, double timeout_s) {
  if (timeout_s > 0.0) (void)wait(timeout_s);
  return receive_at(rx, monotonic_ns());
}

bool UdpDrivePeer::receive_at(cia402::RxArray& rx, std::int64_t now) {
  bool got = false;
  for (int i = 0; i < kMaxDatagramsPerCall; ++i) {
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t n = ::recvfrom(socket_.fd(), rx_buf_, sizeof(rx_buf_), MSG_DONTWAIT | MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        ++stats_.socket_errors;
        stats_.last_errno = errno;
        continue;
      }
      break;
    }
    ++stats_.received;
    if (from.sin_addr.s_addr != engine_ip_ ||
        (params_.local_port != 0 && ntohs(from.sin_port) != params_.local_port)) {
      ++stats_.foreign_host;
      continue;
    }
    BusHeader h;
    cia402::RxArray cmd;
    const auto size = static_cast<std::size_t>(n);
    if (size > kCommandSize || decode_command({rx_buf_, size}, h, cmd) != WireStatus::kOk) {
      ++stats_.malformed;
      continue;
    }
    // The session is its id and its sender: the same id from another port is someone else.
    const bool own = bound_ && h.session == session_ && from.sin_port == sender_port_;
    const bool silent = bound_ && now - last_accepted_ns_ >= timeout_ns_;
    if (!own) {
      if (bound_ && !silent) {
        ++stats_.foreign_session;
        continue;
      }
      // The first session, or a new one after the bound one fell silent: its first valid
      // command is the sequence reference, the feedback numbering starts again.
      bound_ = true;
      session_ = h.session;
      sender_port_ = from.sin_port;
      have_command_ = false;
      sequence_ = 0;
      ++stats_.sessions;
    }
    const SequenceVerdict v =
        have_command_ ? judge_sequence(h.sequence, last_header_.sequence, params_.sequence_window)
                      : SequenceVerdict::kNext;
    if (v != SequenceVerdict::kNext && silent) {
      ++stats_.resyncs;  // the same session back after its silence: re-take the reference
    } else if (v == SequenceVerdict::kOld) {
      ++stats_.old_sequence;
      continue;
    } else if (v == SequenceVerdict::kJump) {
      ++stats_.sequence_jumps;
      continue;
    } else if (have_command_) {
      stats_.sequence_gaps += h.sequence - last_header_.sequence - 1u;
    }
    if (got) ++stats_.superseded;
    have_command_ = true;
    last_header_ = h;
    last_accepted_ns_ = now;
    rx = cmd;
    got = true;
  }
  ++stats_.cycles;
  if (got) {
    ++stats_.accepted;
  } else {
    ++stats_.missing;
  }
  return got;
}

bool UdpDrivePeer::send(const cia402::TxArray& tx, std::uint64_t cycle) {
  if (!bound_) return false;
  BusHeader h;
  h.session = session_;
  h.sequence = ++sequence_;
  h.ack = have_command_ ? last_header_.sequence : 0u;
  h.cycle = cycle;
  const std::size_t size = encode_feedback(h, tx, {tx_buf_, sizeof(tx_buf_)});
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = engine_ip_;
  to.sin_port = sender_port_;
  if (::sendto(socket_.fd(), tx_buf_, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to),
               sizeof(to)) != static_cast<ssize_t>(size)) {
    ++stats_.socket_errors;
    stats_.last_errno = errno;
    return false;
  }
  ++stats_.sent;
  return true;
}

}  // namespace dartcatch::io
