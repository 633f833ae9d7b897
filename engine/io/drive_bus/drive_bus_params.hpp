#pragma once
// Parameters of the drive bus (resources/config/drives.yaml, section `bus`; docs/drive-bus.md).

#include <cstdint>
#include <string>

#include "common/config_node.hpp"

namespace dartcatch::io {

enum class DriveBusBackend : std::uint8_t {
  kInProcess,  ///< directly to a sim::DriveSet (lockstep)
  kUdp,        ///< the UDP protocol of docs/drive-bus.md to dartcatch-sim
};

struct DriveBusParams {
  DriveBusBackend backend = DriveBusBackend::kInProcess;
  std::string peer_host = "127.0.0.1";   ///< IPv4 of the drive peer
  std::uint16_t peer_port = 3402;        ///< the peer's port
  std::string local_host = "127.0.0.1";  ///< IPv4 the engine binds to
  std::uint16_t local_port = 3403;       ///< 0 = ephemeral
  int timeout_cycles = 8;                ///< no valid feedback for this many cycles → kTimeout
  double reply_wait = 0.0;               ///< [s]; 0 = exchange() never waits
  /// [s] the simulator end accepts a new session once the bound one has sent nothing valid for
  /// this long (docs/drive-bus.md, "Sessions"); at least the drives' watchdog time.
  double session_timeout = 0.05;
  /// A sequence number newer than the last accepted by more than this is not believed.
  std::uint32_t sequence_window = 4096;
};

/// Reads the `bus` section of drives.yaml; throws ConfigError naming file, key and range.
[[nodiscard]] DriveBusParams parse_drive_bus_params(const ConfigNode& node);

}  // namespace dartcatch::io
