#pragma once
// Impact prediction (thesis Sect. 6.5, Eq. 6.40–6.48): where and when the dart tip reaches the
// board plane z = z_p, from the current state estimate ẑ⁺[j].
//
// The airborne model (Eq. 6.21) is integrated with Heun's method (Eq. 6.44b) from ẑ⁺[j] with the
// step T_p = T̂_tot / N_p (Eq. 6.48), T̂_tot = h_p(ẑ⁺) / |v̂_z| (Eq. 6.47 with ERRATA's sign),
// until the event function h_p(z) = z_D − l_T cos ϑ cos ψ − z_p (Eq. 6.41) is ≤ 0 (Eq. 6.44c);
// the crossing state is interpolated linearly between the last two steps (Eq. 6.45) and the tip
// position of that state is the predicted impact point (Eq. 6.46). Because |v_z| is not constant
// (lift and the tip's swing), the crossing may need a few more than N_p steps: the loop is bounded
// by max_steps and reports kNoCrossing if the plane is not reached.
//
// Validity (Sect. 7.4, ERRATA): a prediction is used only if the dart is airborne, has travelled
// valid_travel (0.1 m) since the airborne switch and ẑ_D < valid_z (1.7 m). The thresholds are
// those of the throw detector (observer.yaml, throw_detection), passed in as ImpactGating so that
// there is one source for them.
//
// predict() is real-time safe: fixed-size Eigen, bounded loop (max_steps), no allocation, no
// exceptions, no I/O.

#include <cstdint>

#include "common/config_node.hpp"
#include "common/types.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"

namespace dartcatch::tracking {

/// Validity thresholds of Sect. 7.4 (from observer.yaml, throw_detection).
struct ImpactGating {
  double valid_z;       ///< prediction used once ẑ_D < valid_z [m] (1.7 m)
  double valid_travel;  ///< … and ‖r̂_D − r̂_D(switch)‖ ≥ valid_travel [m] (0.1 m)
};

struct ImpactPredictorParams {
  int steps;                  ///< N_p: Heun steps over the flight-time estimate (Eq. 6.48): 80
  int max_steps;              ///< hard bound on the Heun steps (≥ steps)
  double min_approach_speed;  ///< −v̂_z below this: not approaching, no prediction [m/s]
  double max_flight_time;     ///< T̂_tot above this: no prediction [s]
  ImpactGating gating;
};

/// Reads the `impact` section of resources/config/prediction.yaml; the gating thresholds come
/// from the throw detector's configuration. Throws ConfigError naming file, key and range.
ImpactPredictorParams parse_impact_predictor_params(const ConfigNode& node,
                                                    const ImpactGating& gating);

enum class ImpactStatus : std::uint8_t {
  kOk = 0,          ///< prediction computed and valid to use
  kNotAirborne,     ///< prediction computed, but the dart is still hand-held
  kTooEarly,        ///< prediction computed, but travel or ẑ_D gate of Sect. 7.4 not passed
  kNotApproaching,  ///< −v̂_z < min_approach_speed or T̂_tot > max_flight_time: none computed
  kPastBoard,       ///< the tip is already at or behind the board plane (h_p ≤ 0): none computed
  kNoCrossing,      ///< the plane was not reached within max_steps
  kNotFinite,       ///< NaN/Inf in the input or during integration
};

[[nodiscard]] const char* to_string(ImpactStatus s);

struct ImpactInput {
  model::DartState current_state;  ///< ẑ⁺[j] (Eq. 6.44a)
  model::FlightStage current_stage = model::FlightStage::kAirborne;
  Vec3 switch_position = Vec3::Zero();  ///< r̂_D at the airborne switch j_a [m]
};

struct ImpactOutput {
  Vec2 new_impact = Vec2::Zero();   ///< (x̂_p, ŷ_p) in the robot frame [m] (Eq. 6.46)
  double new_time_to_impact = 0.0;  ///< t̂_p − t_j [s]
  model::DartState new_impact_state = model::DartState::Zero();  ///< z̄_p (Eq. 6.45)
  double flight_time_estimate = 0.0;                             ///< T̂_tot (Eq. 6.47) [s]
  int steps = 0;                                                 ///< n_p: Heun steps taken
  bool valid = false;                                            ///< status == kOk
};

class ImpactPredictor {
 public:
  ImpactPredictor(const model::DartParams& dart, const model::BoardParams& board,
                  const ImpactPredictorParams& params);

  /// One prediction. Fills `out` whenever a crossing was computed (also for kNotAirborne and
  /// kTooEarly, so that it can be displayed); otherwise `out` is reset. Real-time safe.
  [[nodiscard]] ImpactStatus predict(const ImpactInput& in, ImpactOutput& out) const;

  /// Event function h_p(z) of Eq. 6.41 [m]: height of the tip above the board plane.
  [[nodiscard]] double event(const model::DartState& z) const;

  [[nodiscard]] const model::DartModel& model() const { return model_; }
  [[nodiscard]] const ImpactPredictorParams& params() const { return params_; }
  [[nodiscard]] double surface_z() const { return surface_z_; }
  /// Moves the board plane z = z_p [m] (the face as the cameras see it). Real-time safe.
  void set_surface_z(double z) { surface_z_ = z; }

 private:
  model::DartModel model_;
  ImpactPredictorParams params_;
  double surface_z_;
};

}  // namespace dartcatch::tracking
