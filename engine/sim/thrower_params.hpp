#pragma once
// Parameters of the simulator's stochastic thrower (resources/config/thrower.yaml, documented in
// docs/configuration.md and docs/simulator.md): named player profiles and the "true" dart that
// differs from the estimator's model (thesis Sect. 6.2; shared/spec/PARAMETERS.md "Throws").
// Parsing allocates and throws (ConfigError naming file, key and range); not real-time.

#include <string>
#include <vector>

#include "common/config_node.hpp"
#include "common/types.hpp"
#include "sim/synthetic_throw_params.hpp"

namespace dartcatch::sim {

/// One player. The release spread is the sim::ThrowerParams of ThrowGenerator; the extra
/// keys give the throw a hand: a right-handed throw is sampled, then a left-handed profile
/// mirrors it in x (x → −x, ẋ → −ẋ, ψ → −ψ, ω₂ → −ω₂, roll rate → −roll rate).
struct ThrowerProfile {
  std::string name;               ///< "amateur", "fast", …
  sim::ThrowerParams throws;      ///< release spread (handheld, release, after_impact)
  bool left_handed = false;       ///< mirror every sampled throw in x
  double release_x_offset = 0.0;  ///< centre of the release x of a right-hander [m]
  double launch_x_offset = 0.0;   ///< the launch starts this far further in x [m]
  double yaw_rate_mean = 0.0;     ///< mean ω₂ at release of a right-hander [rad/s]
  double roll_rate_mean = 0.0;    ///< spin p about the dart axis at release [rad/s]
  double roll_rate_spread = 0.0;  ///< … ± uniform spread [rad/s]
};

/// The true dart: what the estimator's model (Eq. 6.21) leaves out (docs/simulator.md).
struct TrueDartParams {
  double aero_perturbation;  ///< C_f, C_d, C_l each × (1 + U(−a, a)) per throw [1]
  double axial_drag;         ///< k_a: axial deceleration k_a (v·e_zD)² against v·e_zD [1/m]
  double inertia_ratio;      ///< κ = I_axial / I_⊥ of the gyroscopic pitch–yaw coupling [1]
  double integration_rate;   ///< fixed RK4 rate of the true flight [Hz]
  double wall_depth;         ///< a dart missing the face stops this far behind z_p [m]
  /// A dart whose body meets a stuck dart's keeps this share of its approach speed along the
  /// contact normal, reversed (docs/simulator.md "Turns") [1].
  double collision_restitution = 0.3;
};

/// thrower.yaml `turn`: a player's turn of darts (PARAMETERS.md: 2–4 s between darts).
struct TurnParams {
  double interval_min = 2.0;  ///< [s] between two darts' starts, drawn uniformly …
  double interval_max = 4.0;  ///< … up to this
};

struct ThrowerSimParams {
  std::vector<ThrowerProfile> profiles;  ///< in file order; profiles[0] is the default
  TrueDartParams true_dart;
  TurnParams turn;
  /// The profile of this name, or nullptr.
  [[nodiscard]] const ThrowerProfile* find(std::string_view name) const;
};

/// `p` as a fixed-flight thrower (the catch envelope): every throw is released at the speed that
/// makes the estimator's model fly `flight_time` [s] to the board, the rest of p's spread (aim,
/// release height, spin) unchanged; named "<p.name>@<flight_time in ms>ms". Throws
/// std::invalid_argument unless flight_time > 0.
[[nodiscard]] ThrowerProfile with_flight_time(const ThrowerProfile& p, double flight_time);

/// Reads resources/config/thrower.yaml; throws ConfigError naming file, key and range. The
/// profile list must contain "amateur" (the values ThrowGenerator uses) and unique names.
[[nodiscard]] ThrowerSimParams parse_thrower_sim_params(const ConfigNode& node);

}  // namespace dartcatch::sim
