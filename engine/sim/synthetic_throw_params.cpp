#include "sim/synthetic_throw_params.hpp"

namespace dartcatch::sim {
namespace {

Vec2 range(const ConfigNode& n, const char* key, double lo, double hi, const char* unit) {
  const Vec2 r = n.vector<2>(key, lo, hi, unit);
  if (r[0] > r[1]) throw n.error(key, "needs [min, max] with min <= max");
  return r;
}

}  // namespace

ThrowerParams parse_thrower_params(const ConfigNode& node, double after_impact) {
  ThrowerParams p{};
  const ConfigNode h = node.child("handheld");
  p.handheld_duration = range(h, "duration", 0.0, 10.0, "s");
  p.aim_sway = h.number("sway", 0.0, 0.2, "m");
  p.aim_sway_angle = h.number("sway_angle", 0.0, 0.5, "rad");
  p.aim_sway_frequency = range(h, "sway_frequency", 0.0, 20.0, "Hz");
  p.launch_duration = h.number("launch_duration", 0.01, 1.0, "s");
  h.reject_unknown_keys();
  const ConfigNode r = node.child("release");
  p.release_z = range(r, "z", 0.5, 5.0, "m");
  p.release_x = r.number("x", 0.0, 1.0, "m");
  p.release_y = r.number("y", 0.0, 1.0, "m");
  p.speed = range(r, "speed", 0.5, 30.0, "m/s");
  p.aim_sigma = r.number("aim_sigma", 0.0, 0.5, "m");
  p.angle_of_attack = r.number("angle_of_attack", 0.0, 0.5, "rad");
  p.pitch_rate_mean = r.number("pitch_rate_mean", -100.0, 100.0, "rad/s");
  p.pitch_rate_spread = r.number("pitch_rate_spread", 0.0, 100.0, "rad/s");
  p.yaw_rate_spread = r.number("yaw_rate_spread", 0.0, 100.0, "rad/s");
  r.reject_unknown_keys();
  p.after_impact = after_impact;
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::sim
