#pragma once
// Noise model of the tracking cameras (resources/config/camera.yaml; PARAMETERS.md "Tracking
// cameras"). Consumed by the synthetic throws of the tests and by the simulator's cameras.

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::tracking {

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
};

/// Reads resources/config/camera.yaml; throws ConfigError naming file, key and range.
CameraParams parse_camera_params(const ConfigNode& node);

}  // namespace dartcatch::tracking
