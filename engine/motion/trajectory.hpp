#pragma once
// Plain data of the motion layer (thesis ch. 4): trajectory samples, motion limits and the
// parameters of the online trajectory generator (OTG) and its jerk filter. Kept free of any
// algorithm so that consumers (input shapers, controller, telemetry) can include just this.

#include <cstdint>

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::motion {

/// One sample of a trajectory in task space: x, y [m], φ [rad] and their first and second
/// time derivatives ([m/s], [rad/s]; [m/s²], [rad/s²]).
struct TrajectoryPoint {
  Pose position = Pose::Zero();
  Pose velocity = Pose::Zero();
  Pose acceleration = Pose::Zero();
};

/// Kinematic limits of the OTG (Table A.3, Eq. 7.3). Translation limits bound the 2-norm of the
/// (x, y) vectors (Sect. 4.3.1), rotation limits bound |φ̇| and |φ̈| (Sect. 4.3.2).
struct MotionLimits {
  double v_max;          ///< [m/s]   ‖(ẋ, ẏ)‖ ≤ v_max
  double a_max;          ///< [m/s²]  ‖(ẍ, ÿ)‖ ≤ a_max
  double omega_max;      ///< [rad/s] |φ̇| ≤ ω_max
  double omega_dot_max;  ///< [rad/s²] |φ̈| ≤ ω̇_max
};

/// Which jerk-limiting filter follows the OTG (Sect. 4.3.3).
enum class JerkFilterType : std::uint8_t {
  kNone,  ///< unfiltered OTG output (acceleration steps)
  kFir,   ///< moving average of the acceleration (Eq. 4.36/4.37)
  kIir,   ///< n-th order low-pass with one real pole repeated n times (Eq. 4.38)
};

struct JerkFilterParams {
  JerkFilterType type = JerkFilterType::kFir;
  /// j_step [m/s³]: the jerk of the filtered response to an a_max step; sets the FIR length
  /// N = round(a_max / (j_step · T_s)) (Eq. 4.36: 30 / (3000 · 125 µs) = 80 samples).
  double jerk_step = 3000.0;
  int iir_order = 3;         ///< n of Eq. 4.38
  double iir_pole = -400.0;  ///< the (repeated, real, negative) pole p [1/s] of Eq. 4.38
};

struct MotionParams {
  MotionLimits limits{};
  JerkFilterParams filter{};
  double sample_time = 0.0;  ///< T_s [s], the controller's cycle (controller.yaml `rate`)
};

/// Reads resources/config/motion.yaml. `sample_time` [s] is the controller's cycle
/// (control::ControllerParams::sample_time, from controller.yaml `rate`): one source of truth.
/// Throws ConfigError naming file, key and allowed range; also checks the cross-field
/// constraints (FIR length ≥ 1 and bounded, IIR pole stable). Not real-time safe.
[[nodiscard]] MotionParams parse_motion_params(const ConfigNode& node, double sample_time);

/// The same checks as parse_motion_params for a set built in code (live tuning, tests).
/// Throws std::invalid_argument naming the field and its allowed range. Not real-time safe.
void validate_motion_params(const MotionParams& params);

/// FIR length N of Eq. 4.36 for `params` (≥ 1).
[[nodiscard]] int fir_length(const MotionParams& params);

/// Shortest time [s] from rest at `from` to rest at `to` within the limits: per part (the
/// translation's 2-norm, the rotation) the time-optimal bang-bang or trapezoid profile, the
/// larger of the two, plus the jerk filter's delay (FIR: N·T_s; IIR: n/|p|). A lower bound of
/// what the generator takes (it is near time-optimal, trajectory-reference). Real-time safe.
[[nodiscard]] double rest_to_rest_time(const MotionParams& params, const Pose& from,
                                       const Pose& to);

}  // namespace dartcatch::motion
