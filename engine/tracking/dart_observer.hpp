#pragma once
// Discrete extended Kalman filter for the dart state z (thesis Sect. 6.4, Eq. 6.23–6.39), run on
// the measurement times t_j (irregular Δt).
//
// Discretisation (our choice, stated here because Eq. 6.24 uses explicit Euler): the mean is
// propagated with one Heun step ẑ⁻ = ẑ⁺ + Δt/2 (f(ẑ⁺) + f(ẑ⁺ + Δt f(ẑ⁺))), exact for the
// hand-held model and for constant gravity; the transition matrix is the second-order Taylor
// series of exp(FΔt), Φ = I + FΔt + ½(FΔt)², F = ∂f/∂z(ẑ⁺[j−1], u) (Eq. 6.31). Q₁/Q₂ (Eq. 6.29)
// are per-step values at the nominal frame rate and are scaled by Δt·f_nominal, so a late frame
// gets proportionally more process noise.
//
// Measurement update (Eq. 6.35–6.38): R is diagonal (Eq. 6.28), so the nine marker coordinates
// are processed one scalar at a time (sequential update, identical to the batch update of
// Eq. 6.36–6.38 for a linearised model). Each scalar step uses the Joseph form
// P ← (I − k c) P (I − k c)ᵀ + r k kᵀ and P is re-symmetrised, so P stays symmetric positive
// semi-definite even right after the 10⁸·I reset of Eq. 6.39, where a batch 9×9 inverse of
// C P Cᵀ + R would have a condition number of ~10¹⁵. A missing marker gets ρ = missing_residual
// (thesis: 10⁹ m) and, with it, no weight; its rows are skipped.
//
// Everything after construction is real-time safe (fixed-size Eigen, no allocation, no
// exceptions). Degenerate input never produces NaN in the estimate: non-finite markers are
// treated as missing, Δt < 0 is rejected, Δt = 0 skips the propagation, and a non-finite or
// singular-pitch result resets the filter and reports kDiverged.

#include "model/dart_model.hpp"
#include "tracking/marker_assignment.hpp"
#include "tracking/observer_params.hpp"

namespace dartcatch::tracking {

using model::DartState;
using model::FlightStage;
using model::MarkerVector;
using StateCovariance = Eigen::Matrix<double, model::kDartStateDim, model::kDartStateDim>;

enum class ObserverStatus {
  kOk,              ///< propagated and/or updated
  kNoMeasurement,   ///< propagated only: no marker was assigned
  kNotInitialised,  ///< initialise() first
  kTimeReversed,    ///< t_j earlier than the last time: frame ignored, state unchanged
  kGap,             ///< t_j − t_{j−1} > max_dt: frame ignored (the caller should reset)
  kDiverged,        ///< non-finite or singular result: the filter was reset
};

class DartObserver {
 public:
  /// Keeps a reference to `model`, which must outlive the observer.
  DartObserver(const EkfParams& params, const model::DartModel& model);

  /// Eq. 6.30: P[0] = p_initial·I. The mean is not 0 as printed but fitted to the complete
  /// triple (position of D and the axis angles, zero velocity), so that the first linearisation
  /// is taken at the right attitude; with P[0] = 10⁶ I the difference vanishes after one update.
  /// Stage: hand-held. Real-time safe.
  void initialise(const AssignedMarkers& complete, double t);
  void reset();

  /// Steps (A) and (B), Eq. 6.31–6.34: propagate to t [s]. Real-time safe.
  [[nodiscard]] ObserverStatus predict(double t);
  /// Steps (C) and (D), Eq. 6.35–6.38, with the markers the assignment found. Until
  /// complete_after_reset updates with at least two markers have been made after initialise()
  /// or the reset of Eq. 6.39, a lone marker is not used (kNoMeasurement): with P ≈ 10⁸ I one
  /// marker leaves attitude and rates unobservable and the linearised update threw ω₁ to −213
  /// rad/s on a synthetic throw with a missing-marker burst right after the switch.
  /// Real-time safe.
  [[nodiscard]] ObserverStatus update(const AssignedMarkers& markers);

  /// Eq. 6.39: u = 1 from now on and P = p_airborne·I. Real-time safe.
  void switch_to_airborne();

  [[nodiscard]] bool initialised() const { return initialised_; }
  [[nodiscard]] FlightStage stage() const { return stage_; }
  [[nodiscard]] double time() const { return t_; }
  /// ẑ⁺ after update(), ẑ⁻ between predict() and update().
  [[nodiscard]] const DartState& state() const { return z_; }
  [[nodiscard]] const StateCovariance& covariance() const { return P_; }
  /// ŷ = h(ẑ⁻) of the last predict() (Eq. 6.34).
  [[nodiscard]] const MarkerVector& predicted_markers() const { return y_pred_; }
  [[nodiscard]] Vec3 position() const { return z_.head<3>(); }
  [[nodiscard]] Vec3 velocity() const { return z_.segment<3>(3); }
  [[nodiscard]] const EkfParams& params() const { return params_; }
  [[nodiscard]] const model::DartModel& model() const { return model_; }
  /// Updates with ≥ 2 markers since initialise() or switch_to_airborne().
  [[nodiscard]] int complete_updates() const { return complete_updates_; }

  /// Position and axis angles of a complete triple: [x_D, y_D, z_D, ϑ, ψ] via the axis
  /// e_zD = (r_B − r_F)/‖r_B − r_F‖ and r_D = r_F + l_D e_zD (Eq. 6.3, 6.10).
  [[nodiscard]] static DartState fit_complete(const AssignedMarkers& m, const model::DartParams& p);

 private:
  [[nodiscard]] ObserverStatus diverged();

  EkfParams params_;
  const model::DartModel& model_;
  bool initialised_ = false;
  FlightStage stage_ = FlightStage::kHandHeld;
  double t_ = 0.0;
  DartState z_ = DartState::Zero();
  StateCovariance P_ = StateCovariance::Identity();
  MarkerVector y_pred_ = MarkerVector::Zero();
  int complete_updates_ = 0;
};

}  // namespace dartcatch::tracking
