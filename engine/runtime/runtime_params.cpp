#include "runtime/runtime_params.hpp"

namespace dartcatch::runtime {

const char* to_string(CameraSourceKind k) {
  return k == CameraSourceKind::kNatNet ? "natnet" : "simulated";
}

CatchParams parse_catch_params(const ConfigNode& node) {
  CatchParams p{};
  p.home = node.vector<3>("home", -0.6, 0.6, "m, m, rad");
  if (node.has("homing")) {  // optional: logs written before it have none
    const ConfigNode h = node.child("homing");
    const std::vector<double> xi = h.numbers("motor_angles", 0, 6, -1e7, 1e7, "rad");
    if (xi.size() == 6) {
      p.homing_motor_angles = CableVector(Eigen::Map<const CableVector>(xi.data()));
    } else if (!xi.empty()) {
      throw h.error("motor_angles",
                    "needs all six motor angles [rad], or none ([]: the board stands at home when "
                    "a master starts)");
    }
    h.reject_unknown_keys();
  }
  p.hold_time = node.number("hold_time", 0.0, 10.0, "s");
  p.impact_timeout = node.number("impact_timeout", 0.01, 5.0, "s");
  p.lost_dart_timeout = node.number("lost_dart_timeout", 0.01, 10.0, "s");
  p.settle_tolerance = node.number("settle_tolerance", 1e-6, 0.05, "m");
  p.settle_angle_tolerance = node.number("settle_angle_tolerance", 1e-6, 0.5, "rad");
  p.home_tolerance = node.number("home_tolerance", 1e-5, 0.05, "m");
  const ConfigNode w = node.child("watchdog");
  p.watchdog.camera_timeout = w.number("camera_timeout", 0.005, 10.0, "s");
  p.watchdog.drive_timeout_cycles = static_cast<int>(w.integer("drive_timeout_cycles", 1, 10000));
  p.watchdog.max_consecutive_overruns =
      static_cast<int>(w.integer("max_consecutive_overruns", 1, 10000));
  p.watchdog.enable_timeout = w.number("enable_timeout", 0.001, 10.0, "s");
  p.watchdog.operator_timeout = w.number("operator_timeout", 0.05, 10.0, "s");
  w.reject_unknown_keys();
  const ConfigNode st = node.child("stop");
  p.stop.max_time = st.number("max_time", 0.01, 10.0, "s");
  p.stop.rest_speed = st.number("rest_speed", 1e-5, 1.0, "m/s");
  p.stop.rest_angular_speed = st.number("rest_angular_speed", 1e-5, 10.0, "rad/s");
  st.reject_unknown_keys();
  p.snapshot_rate = node.number("snapshot_rate", 1.0, 1000.0, "Hz");
  p.telemetry_rate = node.number("telemetry_rate", 1.0, 8000.0, "Hz");
  const ConfigNode cam = node.child("camera");
  p.camera_source = cam.choice("source", {"simulated", "natnet"}) == "natnet"
                        ? CameraSourceKind::kNatNet
                        : CameraSourceKind::kSimulated;
  cam.reject_unknown_keys();
  const ConfigNode ol = node.child("outer_loop");
  p.outer_loop.enabled = ol.boolean("enabled");
  p.outer_loop.gain = ol.number("gain", 0.0, 1.0, "1");
  p.outer_loop.still_time = ol.number("still_time", 0.0, 1.0, "s");
  p.outer_loop.rest_distance = ol.number("rest_distance", 0.0, 0.1, "m");
  p.outer_loop.rest_angle = ol.number("rest_angle", 0.0, 0.5, "rad");
  p.outer_loop.max_rate = ol.number("max_rate", 1e-4, 1.0, "m/s");
  p.outer_loop.max_angular_rate = ol.number("max_angular_rate", 1e-4, 10.0, "rad/s");
  p.outer_loop.max_offset = ol.number("max_offset", 1e-4, 0.05, "m");
  p.outer_loop.max_angle = ol.number("max_angle", 1e-4, 0.2, "rad");
  p.outer_loop.standstill_time_constant = ol.number("standstill_time_constant", 0.0, 1.0, "s");
  p.outer_loop.standstill_max = ol.number("standstill_max", 0.0, 0.01, "m");
  p.outer_loop.standstill_max_angle = ol.number("standstill_max_angle", 0.0, 0.1, "rad");
  ol.reject_unknown_keys();
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::runtime
