#pragma once
// Parameters of the flight recorder (engine/io/log/throw_log.hpp): resources/config/recorder.yaml,
// documented in docs/configuration.md ("recorder.yaml") and docs/log-format.md.

#include <string>

#include "common/config_node.hpp"

namespace dartcatch::io {

struct RecorderParams {
  std::string folder;   ///< where throw files and session.csv go (not in the YAML: chosen at start)
  int cycle_ring = 0;   ///< capacity of the cycle ring [samples]
  int frame_ring = 0;   ///< capacity of the frame ring [samples]
  int event_ring = 0;   ///< capacity of the event ring [samples]
  int chunk_rows = 0;   ///< HDF5 write batch and largest chunk [rows]
  int compression = 0;  ///< deflate level 0 (off) … 9
  double drain_period = 0.0;      ///< logger thread polling period [s]
  bool fsync = true;              ///< fsync each file before the rename (power-loss safety)
  double replay_lead_time = 0.0;  ///< replay reports the prediction this long before impact [s]
};

/// Reads recorder.yaml; `folder` is left empty. Throws ConfigError naming file, key and range.
[[nodiscard]] RecorderParams parse_recorder_params(const ConfigNode& node);

}  // namespace dartcatch::io
