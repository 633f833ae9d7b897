#pragma once
// Parameters of the dart tracking pipeline (thesis Sect. 6.3, 6.4 and 7.4): marker assignment,
// the EKF, throw detection and the tracker. Defaults and their units in
// resources/config/observer.yaml; documented in docs/configuration.md ("observer.yaml").

#include "common/config_node.hpp"
#include "common/types.hpp"
#include "tracking/board_pose.hpp"
#include "tracking/stuck_darts.hpp"

namespace dartcatch::tracking {

using StateVector = Eigen::Matrix<double, 10, 1>;  ///< z (Eq. 6.8) or a per-state diagonal

/// Marker assignment (Sect. 6.3).
struct AssignmentParams {
  double distance_tolerance;    ///< allowed |d_measured − d_model| of a marker pair [m]
  double acquisition_radius;    ///< without prior: neighbourhood around a marker [m]
  double search_box;            ///< with prior: half edge of the box around r̂_D [m]
  double max_prediction_error;  ///< with prior: largest ‖r_mk − ŷ_i‖ of an accepted marker [m]
  double lost_time;             ///< T_lost: no valid match for this long → track dropped [s]
};

/// Discrete EKF on the measurement times t_j (Sect. 6.4).
struct EkfParams {
  double nominal_rate;      ///< frame rate at which Q₁/Q₂ are per-step values [Hz]
  StateVector q_handheld;   ///< diag Q₁ per nominal step (Eq. 6.29), units of z²
  StateVector q_airborne;   ///< diag Q₂ per nominal step (Eq. 6.29)
  double r_mk;              ///< R_mk [m] of Eq. 6.28: marker variance = R_mk·ρ_i·axis_scale
  Vec3 axis_scale;          ///< per-axis factor of the marker variance (x noisier, Sect. 7.4) [1]
  double default_residual;  ///< ρ used when the source gives none [m]
  double min_residual;      ///< ρ is clamped from below to this [m]
  double missing_residual;  ///< ρ of a missing marker (thesis: 10⁹ m)
  double p_initial;         ///< P[0] = p_initial·I (Eq. 6.30: 10⁶)
  double p_airborne;        ///< P[j_a] = p_airborne·I at the switch (Eq. 6.39: 10⁸)
  double max_dt;            ///< a larger gap between frames resets the track [s]
  double max_innovation;    ///< a marker innovation beyond this is treated as missing [m]
  /// After initialise() or the reset of Eq. 6.39 the prior is discarded: until this many updates
  /// with at least two markers (which fix position and attitude) have been made, a lone marker
  /// is not used (it leaves attitude and rates unobservable).
  int complete_after_reset;
  /// Consistency gate on a whole measurement update: its normalised innovation squared
  /// νᵀ (C P⁻ Cᵀ + R)⁻¹ ν above this rejects the update (0: no gate) [1].
  double max_nis;
};

/// Throw detection state machine (Sect. 6.4, thresholds of Sect. 7.4).
struct ThrowDetectorParams {
  double arm_z;          ///< a track must have been seen with ẑ_D above this [m]
  double airborne_z;     ///< airborne once ẑ_D below this (Sect. 7.4: 1.8 m) [m]
  double min_speed;      ///< … and −ż_D above this [m/s]
  double valid_z;        ///< prediction used once ẑ_D below this (1.7 m) [m]
  double valid_travel;   ///< … and the dart travelled this far since the switch (0.1 m) [m]
  double impact_margin;  ///< impacted once the tip is this close to the board plane [m]
};

struct TrackerParams {
  int max_tracks;  ///< darts followed at once before a throw (1..kMaxTracks)
  /// After this many consecutive updates of the airborne track rejected by ekf.max_nis, the
  /// airborne filter restarts from the frame's complete triple (Eq. 6.39) instead of losing the
  /// track after T_lost (0: never) [1].
  int restart_after_rejections;
};

struct ObserverParams {
  AssignmentParams assignment;
  EkfParams ekf;
  ThrowDetectorParams throw_detection;
  TrackerParams tracker;
  BoardPoseParams board;  ///< the board seen by the cameras (board_pose.hpp)
  StuckDartParams stuck;  ///< the darts in the board (stuck_darts.hpp)
};

/// Reads resources/config/observer.yaml; throws ConfigError naming file, key and range.
ObserverParams parse_observer_params(const ConfigNode& node);

}  // namespace dartcatch::tracking
