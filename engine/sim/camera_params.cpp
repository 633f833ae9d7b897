#include "sim/camera_params.hpp"

#include <vector>

namespace dartcatch::sim {

CameraParams parse_camera_params(const ConfigNode& node) {
  CameraParams p{};
  p.rate = node.number("rate", 1.0, 10000.0, "Hz");
  p.noise_sigma = node.vector<3>("noise_sigma", 0.0, 0.1, "m");
  p.residual_scale = node.number("residual_scale", 1e-6, 0.1, "m");
  const ConfigNode m = node.child("missing");
  p.missing_probability = m.number("probability", 0.0, 0.9, "1");
  p.missing_mean_burst = m.number("mean_burst", 1.0, 1000.0, "frames");
  m.reject_unknown_keys();
  // The chain enters a burst with p q / (1 − p), q = 1 / mean_burst: a probability only if
  // mean_burst >= p / (1 − p) (camera_model.hpp).
  if (p.missing_probability / p.missing_mean_burst > 1.0 - p.missing_probability) {
    throw m.error("mean_burst", "must be >= probability / (1 - probability)");
  }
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
  const ConfigNode s = node.child("static_markers");
  auto points = [&](const char* key, std::array<Vec3, kMaxStaticMarkers>& out) {
    const std::vector<double> v = s.numbers(key, 0, 3 * kMaxStaticMarkers, -10.0, 10.0, "m");
    if (v.size() % 3 != 0) throw s.error(key, "needs x, y, z per marker (a multiple of 3)");
    for (std::size_t i = 0; i < v.size() / 3; ++i)
      out[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    return static_cast<int>(v.size() / 3);
  };
  p.board_marker_count = points("board", p.board_markers);
  p.frame_marker_count = points("frame", p.frame_markers);
  s.reject_unknown_keys();
  // The engine's side (written by `calibrate cameras` and `calibrate latency`). Optional, the
  // identity without: configurations and throw logs from before commissioning have neither.
  if (node.has("extrinsic")) {
    const ConfigNode e = node.child("extrinsic");
    p.registration.translation = e.vector<3>("translation", -0.5, 0.5, "m");
    p.registration.rotation = e.vector<3>("rotation", -0.5, 0.5, "rad");
    e.reject_unknown_keys();
  }
  if (node.has("clock_offset")) {
    p.registration.clock_offset = node.number("clock_offset", -0.1, 0.1, "s");
  }
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::sim
