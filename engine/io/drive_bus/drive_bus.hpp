#pragma once
// The drive bus: CiA 402 process data of the six axes, exchanged once per control cycle
// (issue 7, "Drive bus"; docs/drive-bus.md). The runtime talks to this interface only; behind
// it sit the simulated drives in-process (lockstep), the UDP link to dartcatch-sim, and — not
// built here — an EtherCAT master (docs/drive-bus.md, "An EtherCAT backend").
//
// One cycle: exchange(rx, tx) hands this cycle's commands to the drives and returns the newest
// feedback, latched at the start of the cycle (before the drives apply `rx`). A controller that
// computes its next command from `tx` therefore acts one control cycle later — as on EtherCAT,
// where the outputs computed in cycle k travel in the frame of cycle k+1.

#include <cstdint>
#include <memory>

#include "common/cia402.hpp"
#include "io/drive_bus/drive_bus_params.hpp"

namespace dartcatch::io {

enum class BusStatus : std::uint8_t {
  kOk,           ///< `tx` holds new feedback
  kStale,        ///< no new feedback this cycle; `tx` holds the last (fewer than timeout_cycles)
  kTimeout,      ///< no valid feedback for timeout_cycles cycles (or never): stop the robot
  kSocketError,  ///< the send failed (counted); `tx` as for kStale/kTimeout
};

[[nodiscard]] const char* to_string(BusStatus s);

struct BusStats {
  std::uint64_t cycles = 0;           ///< exchange() calls
  std::uint64_t sent = 0;             ///< datagrams sent
  std::uint64_t received = 0;         ///< datagrams received, all sources
  std::uint64_t accepted = 0;         ///< valid, newer datagrams used
  std::uint64_t missing = 0;          ///< cycles without new feedback (late or lost)
  std::uint64_t foreign_host = 0;     ///< from another address or port than the peer
  std::uint64_t malformed = 0;        ///< failed decode (size, magic, version, kind, session 0,
                                      ///< values)
  std::uint64_t foreign_session = 0;  ///< valid, but of another session (engine: not its own;
                                      ///< simulator: not the bound session's id and sender
                                      ///< while that session is live): dropped
  std::uint64_t old_sequence = 0;     ///< duplicate or older sequence number: dropped
  std::uint64_t sequence_jumps = 0;   ///< newer by more than sequence_window: dropped, not
                                      ///< believed (the last accepted stays the reference)
  std::uint64_t sequence_gaps = 0;    ///< sequence numbers skipped (datagrams lost)
  std::uint64_t sessions = 0;         ///< engine: sessions opened (1); simulator: sessions bound
                                      ///< (the first and each takeover after a silence)
  std::uint64_t resyncs = 0;     ///< own-session datagrams accepted after a silence although old
                                 ///< or beyond the window (the sequence reference re-taken)
  std::uint64_t superseded = 0;  ///< valid but a newer one arrived in the same cycle
  std::uint64_t timeouts = 0;    ///< entries into kTimeout
  std::uint64_t socket_errors = 0;
  int last_errno = 0;
};

class DriveBus {
 public:
  virtual ~DriveBus() = default;
  /// Real-time safe: no allocation, no locks; the UDP backend does one non-blocking sendto and
  /// non-blocking recvfrom calls (and, only if reply_wait > 0, a bounded ppoll).
  [[nodiscard]] virtual BusStatus exchange(const cia402::RxArray& rx, cia402::TxArray& tx) = 0;
  [[nodiscard]] virtual const BusStats& stats() const = 0;
};

}  // namespace dartcatch::io
