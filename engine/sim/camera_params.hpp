#pragma once
// Noise model of the tracking cameras (resources/config/camera.yaml; PARAMETERS.md "Tracking
// cameras"). Consumed by the synthetic throws of the tests and by the simulator's cameras.

#include <array>

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::sim {

/// Most static markers per group (board, frame) in camera.yaml static_markers.
inline constexpr int kMaxStaticMarkers = 8;

struct CameraParams {
  double rate;                 ///< frame rate [Hz]
  Vec3 noise_sigma;            ///< σ of the marker position per axis [m]
  double residual_scale;       ///< reported ρ = residual_scale·(0.5 + U(0,1)) [m]
  double missing_probability;  ///< stationary fraction of frames a marker is missing [1]
  double missing_mean_burst;   ///< mean run length of missing frames [frames] (≥ 1)
  int ghosts_max;              ///< 0..ghosts_max ghost markers per frame
  Vec3 ghost_min;              ///< ghost volume [m]
  Vec3 ghost_max;              ///< [m]
  double latency_min;          ///< [s]
  double latency_max;          ///< [s]
  double latency_jitter;       ///< σ [s]
  /// Static markers (camera.yaml static_markers; the simulator's cameras show them, default none):
  /// on the board [x_b, y_b] in board coordinates and z in the robot frame [m], they move with
  /// the board pose (r + R(φ) b); on the frame, fixed in the robot frame [m].
  int board_marker_count = 0;
  std::array<Vec3, kMaxStaticMarkers> board_markers{};
  int frame_marker_count = 0;
  std::array<Vec3, kMaxStaticMarkers> frame_markers{};
};

/// Reads resources/config/camera.yaml; throws ConfigError naming file, key and range.
CameraParams parse_camera_params(const ConfigNode& node);

}  // namespace dartcatch::sim
