#pragma once
// Parameters of the PD+ controller (Eq. 3.15/3.17), the cable force limits (Eq. 3.10/3.11) and
// the safety reactions. Defaults in resources/config/controller.yaml.

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::control {

struct ForceLimits {
  double tau_min;  ///< [N] lower cable force limit (Eq. 3.11, ERRATA: 10 N)
  double tau_max;  ///< [N] upper cable force limit (Eq. 3.11: 280 N)
  double tau_d;    ///< [N] desired pretension τ_d (Sect. 3.1.3: 50 N)
  /// Planning margin Δ [N] and winch-inertia reserve r [1] (issue 16): the controller's
  /// distribution keeps τ_i ≥ τ_min + Δ + r·m_w·max(q̈_d,i, 0) while that is feasible (else the
  /// plain limits). Δ covers the undershoot of a cable's tension below the motor's pull when the
  /// commanded force falls fast (the drum–cable mode), r the share of the winch-inertia
  /// feedforward that a paying-out cable does not get; 0 and 0: the thesis's plain τ_min.
  double margin = 0.0;
  double winch_inertia_reserve = 0.0;
  /// λ [s]: a cable's planned force approaches that raised bound no faster than exp(−t/λ) — the
  /// tension lags a falling pull by about the drum–cable mode's 2ζ/ω (≈ 1 ms), so a force that
  /// falls with headroom h in λ undershoots by ≈ h·(1 ms)/λ < h. 0: no limit.
  double approach_time = 0.0;
};

/// Coulomb friction compensation (docs/control.md "Friction compensation"; beyond the thesis,
/// whose PD+ leaves the guiding surface's stiction as a standstill error, Sect. 7.2): the wrench
/// gets a push against the following error, −F_c tanh(|e| / w) e/|e| (x, y) and
/// −T_c tanh(e_φ / w_φ) (φ), while the controller follows set-points — never in a stop.
/// force = torque = 0: off (the thesis's PD+; a configuration without the section).
struct FrictionCompensation {
  double force = 0.0;           ///< F_c [N]
  double torque = 0.0;          ///< T_c [N·m]
  double width = 3e-4;          ///< w: the push is tanh(1) = 76 % of F_c at |e| = w [m]
  double angular_width = 4e-3;  ///< w_φ [rad]
};

struct ControllerParams {
  double sample_time;  ///< T_s [s] (8 kHz → 125 µs)
  double kp;           ///< K_P [N/m] (Eq. 3.17)
  double kd;           ///< K_D [N·s/m]
  double kp_phi;       ///< K_P,φ [N·m/rad]
  double kd_phi;       ///< K_D,φ [N·m·s/rad]
  ForceLimits forces;
  FrictionCompensation friction;
  /// Controlled stop after a fault: deceleration of the set-point [m/s²] and [rad/s²].
  double stop_deceleration;
  double stop_angular_deceleration;
  /// … and its jerk [m/s³] and [rad/s³]: the stop's deceleration builds up at this rate.
  double stop_jerk;
  double stop_angular_jerk;
  /// Largest tolerated tracking error before the controller stops the robot [m] and [rad].
  double max_position_error;
  double max_angle_error;

  [[nodiscard]] Matrix3 kp_matrix() const;
  [[nodiscard]] Matrix3 kd_matrix() const;
};

/// Reads resources/config/controller.yaml; throws ConfigError naming file, key and range.
ControllerParams parse_controller_params(const ConfigNode& node);

}  // namespace dartcatch::control
