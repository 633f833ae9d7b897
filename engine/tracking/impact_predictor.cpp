#include "tracking/impact_predictor.hpp"

#include <cmath>

namespace dartcatch::tracking {

using model::DartState;
using model::FlightStage;

ImpactPredictorParams parse_impact_predictor_params(const ConfigNode& node,
                                                    const ImpactGating& gating) {
  ImpactPredictorParams p{};
  p.steps = static_cast<int>(node.integer("steps", 2, 10000));
  p.max_steps = static_cast<int>(node.integer("max_steps", 2, 100000));
  if (p.max_steps < p.steps) throw node.error("max_steps", "must be at least 'steps'");
  p.min_approach_speed = node.number("min_approach_speed", 1e-3, 100.0, "m/s");
  p.max_flight_time = node.number("max_flight_time", 1e-3, 100.0, "s");
  node.reject_unknown_keys();
  p.gating = gating;
  return p;
}

const char* to_string(ImpactStatus s) {
  switch (s) {
    case ImpactStatus::kOk:
      return "ok";
    case ImpactStatus::kNotAirborne:
      return "not airborne";
    case ImpactStatus::kTooEarly:
      return "too early (travel/height gate)";
    case ImpactStatus::kNotApproaching:
      return "not approaching the board";
    case ImpactStatus::kPastBoard:
      return "tip already at or behind the board plane";
    case ImpactStatus::kNoCrossing:
      return "board plane not reached within max_steps";
    case ImpactStatus::kNotFinite:
      return "non-finite input or result";
  }
  return "?";
}

ImpactPredictor::ImpactPredictor(const model::DartParams& dart, const model::BoardParams& board,
                                 const ImpactPredictorParams& params)
    : model_(dart), params_(params), surface_z_(board.surface_z) {}

double ImpactPredictor::event(const DartState& z) const {
  // Eq. 6.41
  return z[model::kPosZ] -
         model_.params().l_T * std::cos(z[model::kPitch]) * std::cos(z[model::kYaw]) - surface_z_;
}

ImpactStatus ImpactPredictor::predict(const ImpactInput& in, ImpactOutput& out) const {
  out = ImpactOutput{};
  const DartState& z0 = in.current_state;
  if (!z0.allFinite() || !in.switch_position.allFinite()) return ImpactStatus::kNotFinite;
  const double h0 = event(z0);
  if (h0 <= 0.0) return ImpactStatus::kPastBoard;
  const double vz = z0[model::kVelZ];
  // Eq. 6.47 (ERRATA: v̂_z < 0 when approaching, T̂_tot = h_p / |v̂_z|).
  if (-vz < params_.min_approach_speed) return ImpactStatus::kNotApproaching;
  const double t_tot = h0 / -vz;
  if (t_tot > params_.max_flight_time) return ImpactStatus::kNotApproaching;
  const double dt = t_tot / params_.steps;  // Eq. 6.48

  DartState z = z0;
  double h = h0;
  int n = 0;
  bool crossed = false;
  DartState z_prev = z;
  double h_prev = h;
  while (n < params_.max_steps) {
    // Heun step, Eq. 6.44b
    const DartState dz1 = model_.derivative(z, FlightStage::kAirborne) * dt;
    const DartState dz2 = model_.derivative(z + dz1, FlightStage::kAirborne) * dt;
    z_prev = z;
    h_prev = h;
    z += 0.5 * (dz1 + dz2);
    ++n;
    h = event(z);
    if (!std::isfinite(h)) return ImpactStatus::kNotFinite;
    if (h <= 0.0) {  // Eq. 6.44c
      crossed = true;
      break;
    }
  }
  out.steps = n;
  out.flight_time_estimate = t_tot;
  if (!crossed) return ImpactStatus::kNoCrossing;

  // Eq. 6.45: linear interpolation between steps n_p − 1 and n_p (h_prev > 0 ≥ h).
  const double s = h / (h - h_prev);  // fraction of the last step after the crossing, in [0, 1)
  const DartState zp = z - (z - z_prev) * s;
  const Vec3 tip = model_.tip(zp);  // Eq. 6.46
  if (!zp.allFinite()) return ImpactStatus::kNotFinite;
  out.new_impact_state = zp;
  out.new_impact = tip.head<2>();
  out.new_time_to_impact = (n - s) * dt;

  if (in.current_stage != FlightStage::kAirborne) return ImpactStatus::kNotAirborne;
  const double travelled = (z0.head<3>() - in.switch_position).norm();
  if (travelled < params_.gating.valid_travel || !(z0[model::kPosZ] < params_.gating.valid_z)) {
    return ImpactStatus::kTooEarly;
  }
  out.valid = true;
  return ImpactStatus::kOk;
}

}  // namespace dartcatch::tracking
