#pragma once
// Release spread of a (proposed) amateur thrower for synthetic throws (shared/spec/PARAMETERS.md
// "Throws"); one profile of resources/config/thrower.yaml (the file is read by
// sim::parse_thrower_sim_params; config::Config::thrower is its "amateur" profile), documented in
// docs/configuration.md.

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::sim {

struct ThrowerParams {
  Vec2 handheld_duration;    ///< [min, max] of the aiming phase [s]
  double aim_sway;           ///< amplitude of the slow aiming motion per axis [m]
  double aim_sway_angle;     ///< amplitude of the aiming motion of ϑ and ψ [rad]
  Vec2 aim_sway_frequency;   ///< [min, max] of the aiming motion's frequency [Hz]
  double launch_duration;    ///< acceleration to release [s]
  Vec2 release_z;            ///< [min, max] of z at release [m]
  double release_x;          ///< release x uniform in ±release_x [m]
  double release_y;          ///< release y uniform in ±release_y around the bull height [m]
  Vec2 speed;                ///< [min, max] release speed [m/s]
  double aim_sigma;          ///< σ of the aimed point on the board around the bull [m]
  double angle_of_attack;    ///< |α_x|, |α_y| uniform within this at release [rad]
  double pitch_rate_mean;    ///< ω₁ at release: mean … [rad/s]
  double pitch_rate_spread;  ///< … ± uniform spread [rad/s]
  double yaw_rate_spread;    ///< ω₂ at release uniform in ± this [rad/s]
  double after_impact;       ///< frames are generated this long after impact [s]
  /// > 0: every throw flies this long in the estimator's model — the release speed is solved for
  /// it (sim::speed_for_flight) instead of drawn from `speed`, the rest of the spread unchanged.
  /// Not a thrower.yaml key: the fixed-flight variant of a profile that `dartcatch-cli
  /// envelope` sweeps (sim::with_flight_time). 0: the speed is drawn [s].
  double flight_time = 0.0;
};

/// Reads the `handheld` and `release` sections of one profile of thrower.yaml (and rejects any
/// key of `node` not read before or here); `after_impact` [s] is the file's top-level key.
/// Throws ConfigError naming file, key and range.
ThrowerParams parse_thrower_params(const ConfigNode& node, double after_impact);

}  // namespace dartcatch::sim
