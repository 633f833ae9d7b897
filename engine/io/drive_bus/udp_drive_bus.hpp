#pragma once
// The UDP drive bus (docs/drive-bus.md): UdpDriveBus is the engine's end, UdpDrivePeer the
// simulator's (dartcatch-sim). Both bind IPv4 loopback by default, accept datagrams only from
// the configured peer address (and port, where it is fixed), and count and drop malformed,
// foreign and old-sequence datagrams. Sockets are non-blocking; construction throws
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
  /// Binds local_host:local_port, sends to and accepts only from peer_host:peer_port.
  explicit UdpDriveBus(const DriveBusParams& params);

  [[nodiscard]] BusStatus exchange(const cia402::RxArray& rx, cia402::TxArray& tx) override;
  [[nodiscard]] const BusStats& stats() const override { return stats_; }
  [[nodiscard]] std::uint16_t local_port() const { return socket_.port(); }
  /// Header of the newest accepted feedback (its ack is the newest command the peer had).
  [[nodiscard]] const BusHeader& last_header() const { return last_header_; }

 private:
  /// Drains the socket; true if a valid, newer feedback was taken.
  bool drain();

  DriveBusParams params_;
  std::uint32_t peer_ip_;
  UdpSocket socket_;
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
/// tests), accepts commands only from local_host (and local_port if it is non-zero) and
/// replies to the address of the newest valid command.
class UdpDrivePeer {
 public:
  explicit UdpDrivePeer(const DriveBusParams& params, int port = -1);

  /// Receives what has arrived, waiting up to `timeout_s` [s] for the first datagram (0 = do
  /// not wait). Returns true and fills `rx` if a valid, newer command was among them.
  bool receive(cia402::RxArray& rx, double timeout_s);
  /// Sends `tx` to the engine (once an engine address is known); false if it could not.
  bool send(const cia402::TxArray& tx, std::uint64_t cycle);

  [[nodiscard]] const BusStats& stats() const { return stats_; }
  [[nodiscard]] std::uint16_t port() const { return socket_.port(); }
  [[nodiscard]] bool has_engine() const { return engine_port_ != 0; }
  [[nodiscard]] const BusHeader& last_header() const { return last_header_; }

 private:
  DriveBusParams params_;
  std::uint32_t engine_ip_;
  std::uint16_t engine_port_ = 0;  ///< network byte order once known
  UdpSocket socket_;
  std::uint32_t sequence_ = 0;
  bool have_command_ = false;
  BusHeader last_header_;
  BusStats stats_;
  std::uint8_t tx_buf_[kFeedbackSize] = {};
  std::uint8_t rx_buf_[kCommandSize + 1] = {};
};

}  // namespace dartcatch::io
