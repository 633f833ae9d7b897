#include "sim/thrower_params.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

namespace dartcatch::sim {

const ThrowerProfile* ThrowerSimParams::find(std::string_view name) const {
  for (const ThrowerProfile& p : profiles) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

ThrowerProfile with_flight_time(const ThrowerProfile& p, double flight_time) {
  if (!(flight_time > 0.0) || !std::isfinite(flight_time)) {
    throw std::invalid_argument("thrower: a fixed flight time must be > 0 s");
  }
  ThrowerProfile v = p;
  v.throws.flight_time = flight_time;
  v.name = p.name + "@" + std::to_string(std::lround(flight_time * 1e3)) + "ms";
  return v;
}

ThrowerSimParams parse_thrower_sim_params(const ConfigNode& node) {
  ThrowerSimParams out;
  const double after_impact = node.number("after_impact", 0.0, 1.0, "s");
  std::set<std::string> names;
  for (const ConfigNode& n : node.list("profiles", 1, 32)) {
    ThrowerProfile p;
    p.name = n.text("name");
    if (p.name.empty()) throw n.error("name", "must not be empty");
    if (!names.insert(p.name).second) throw n.error("name", "'" + p.name + "' is given twice");
    const ConfigNode h = n.child("hand");
    p.left_handed = h.boolean("left_handed");
    p.release_x_offset = h.number("release_x_offset", -0.5, 0.5, "m");
    p.launch_x_offset = h.number("launch_x_offset", -0.5, 0.5, "m");
    p.yaw_rate_mean = h.number("yaw_rate_mean", -50.0, 50.0, "rad/s");
    h.reject_unknown_keys();
    const ConfigNode s = n.child("spin");
    p.roll_rate_mean = s.number("roll_rate_mean", -500.0, 500.0, "rad/s");
    p.roll_rate_spread = s.number("roll_rate_spread", 0.0, 500.0, "rad/s");
    s.reject_unknown_keys();
    p.throws = sim::parse_thrower_params(n, after_impact);  // rejects unknown keys of n
    out.profiles.push_back(std::move(p));
  }
  if (out.find("amateur") == nullptr) {
    throw node.error("profiles", "must contain a profile named 'amateur'");
  }
  const ConfigNode t = node.child("true_dart");
  TrueDartParams& d = out.true_dart;
  d.aero_perturbation = t.number("aero_perturbation", 0.0, 0.9, "1");
  d.axial_drag = t.number("axial_drag", 0.0, 1.0, "1/m");
  d.inertia_ratio = t.number("inertia_ratio", 0.0, 1.0, "1");
  d.integration_rate = t.number("integration_rate", 100.0, 1e6, "Hz");
  d.wall_depth = t.number("wall_depth", 0.0, 1.0, "m");
  d.collision_restitution = t.number("collision_restitution", 0.0, 1.0, "1");
  t.reject_unknown_keys();
  const ConfigNode u = node.child("turn");
  out.turn.interval_min = u.number("interval_min", 0.5, 60.0, "s");
  out.turn.interval_max = u.number("interval_max", out.turn.interval_min, 60.0, "s");
  u.reject_unknown_keys();
  node.reject_unknown_keys();
  return out;
}

}  // namespace dartcatch::sim
