#pragma once
// The UDP drive bus (docs/drive-bus.md): UdpDriveBus is the engine's end, UdpDrivePeer the
// simulator's (dartcatch-sim). Both bind IPv4 loopback by default, accept datagrams only from
// the configured peer address (and port, where it is fixed), and count and drop malformed,
// foreign and old-sequence datagrams. The engine opens a session (a random 64-bit id in every
// command); the peer serves one session at a time and takes a new one only after the bound one
// fell silent for `session_timeout`. Sockets are non-blocking; construction throws
// std::runtime_error with the OS's reason, the cyclic calls never throw or allocate.

#include <cstdint>

#include "io/drive_bus/drive_bus.hpp"
#include "io/drive_bus/wire.hpp"

namespace dartcatch::io {

/// A non-blocking IPv4 UDP socket bound to an address (network byte order) and port (0 =
/// ephemeral). Closes on destruction.
class UdpSocket {
 public:
  UdpSocket(std::uint32_t address, std::uint16_t port, const char* what);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] std::uint16_t port() const { return port_; }  ///< host byte order

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

class UdpDriveBus final : public DriveBus {
 public:
  /// Binds local_host:local_port, sends to and accepts only from peer_host:peer_port, and opens
  /// a session with a random id (std::random_device, never 0).
  explicit UdpDriveBus(const DriveBusParams& params);

  [[nodiscard]] BusStatus exchange(const cia402::RxArray& rx, cia402::TxArray& tx) override;
  [[nodiscard]] const BusStats& stats() const override { return stats_; }
  [[nodiscard]] std::uint16_t local_port() const { return socket_.port(); }
  [[nodiscard]] std::uint64_t session() const { return session_; }
  /// Header of the newest accepted feedback (its ack is the newest command the peer had).
  [[nodiscard]] const BusHeader& last_header() const { return last_header_; }
  /// Waits up to `timeout_s` [s] until a datagram is waiting (ppoll). Not for the real-time
  /// loop: lockstep clients and tests.
  bool wait(double timeout_s) const;

 private:
  /// Drains the socket; true if a valid, newer feedback of this session was taken.
  bool drain();

  DriveBusParams params_;
  std::uint32_t peer_ip_;
  UdpSocket socket_;
  std::uint64_t session_;
  std::uint32_t sequence_ = 0;
  std::uint64_t cycle_ = 0;
  bool have_feedback_ = false;
  BusHeader last_header_;
  cia402::TxArray last_tx_{};
  BusStats stats_;
  int missing_ = 0;
  bool timed_out_ = false;
  std::uint8_t tx_buf_[kCommandSize] = {};
  std::uint8_t rx_buf_[kFeedbackSize + 1] = {};  ///< one byte more: detects oversized datagrams
};

/// The simulator's end: binds peer_host:peer_port (or `port` if it is ≥ 0; 0 = ephemeral, for
/// tests) and accepts commands only from local_host (and local_port if it is non-zero). It binds
/// to the first session it hears (the session id and the sender's address and port), answers only
/// that sender and drops every other datagram (foreign_session). Once the bound session has sent
/// nothing accepted for `session_timeout`, the next valid command binds, whoever sends it: a new
/// session (sessions + 1) or the same one back; either way its first sequence number is the new
/// reference.
class UdpDrivePeer {
 public:
  explicit UdpDrivePeer(const DriveBusParams& params, int port = -1);

  /// wait(timeout_s), then receive_at(rx, CLOCK_MONOTONIC now).
  bool receive(cia402::RxArray& rx, double timeout_s);
  /// Receives what has arrived (non-blocking) at time `now_ns` [ns], the clock of the session
  /// timeout (any monotonic clock, used consistently). True and `rx` filled if a valid, newer
  /// command of the bound session was among them. Real-time safe.
  bool receive_at(cia402::RxArray& rx, std::int64_t now_ns);
  /// Waits up to `timeout_s` [s] (0 = not at all) until a datagram is waiting (ppoll).
  bool wait(double timeout_s) const;
  /// Sends `tx` to the bound session's sender; false if there is none or the send failed.
  bool send(const cia402::TxArray& tx, std::uint64_t cycle);

  [[nodiscard]] const BusStats& stats() const { return stats_; }
  [[nodiscard]] std::uint16_t port() const { return socket_.port(); }
  [[nodiscard]] bool has_engine() const { return bound_; }
  /// The bound session's id (0 before the first).
  [[nodiscard]] std::uint64_t session() const { return session_; }
  [[nodiscard]] std::uint16_t engine_port() const;  ///< the bound sender's port (host order)
  [[nodiscard]] const BusHeader& last_header() const { return last_header_; }

 private:
  DriveBusParams params_;
  std::uint32_t engine_ip_;
  std::int64_t timeout_ns_;
  UdpSocket socket_;
  bool bound_ = false;
  std::uint64_t session_ = 0;      ///< the bound session's id
  std::uint16_t sender_port_ = 0;  ///< the bound session's port, network byte order
  std::int64_t last_accepted_ns_ = 0;
  std::uint32_t sequence_ = 0;
  bool have_command_ = false;
  BusHeader last_header_;
  BusStats stats_;
  std::uint8_t tx_buf_[kFeedbackSize] = {};
  std::uint8_t rx_buf_[kCommandSize + 1] = {};
};

}  // namespace dartcatch::io
