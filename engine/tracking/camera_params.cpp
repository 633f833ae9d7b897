#include "tracking/camera_params.hpp"

namespace dartcatch::tracking {

CameraParams parse_camera_params(const ConfigNode& node) {
  CameraParams p{};
  p.rate = node.number("rate", 1.0, 10000.0, "Hz");
  p.noise_sigma = node.vector<3>("noise_sigma", 0.0, 0.1, "m");
  p.residual_scale = node.number("residual_scale", 1e-6, 0.1, "m");
  const ConfigNode m = node.child("missing");
  p.missing_probability = m.number("probability", 0.0, 0.9, "1");
  p.missing_mean_burst = m.number("mean_burst", 1.0, 1000.0, "frames");
  m.reject_unknown_keys();
  const ConfigNode g = node.child("ghosts");
  p.ghosts_max = static_cast<int>(g.integer("max_per_frame", 0, 16));
  p.ghost_min = g.vector<3>("volume_min", -10.0, 10.0, "m");
  p.ghost_max = g.vector<3>("volume_max", -10.0, 10.0, "m");
  g.reject_unknown_keys();
  if ((p.ghost_min.array() >= p.ghost_max.array()).any()) {
    throw g.error("volume_min", "must be below volume_max in every axis");
  }
  const ConfigNode l = node.child("latency");
  p.latency_min = l.number("min", 0.0, 1.0, "s");
  p.latency_max = l.number("max", 0.0, 1.0, "s");
  p.latency_jitter = l.number("jitter", 0.0, 0.1, "s");
  l.reject_unknown_keys();
  if (p.latency_min > p.latency_max) throw l.error("min", "must not exceed latency.max");
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::tracking
