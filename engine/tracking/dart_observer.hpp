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
// Eq. 6.36–6.38 for a linearised model). A missing marker gets ρ = missing_residual (thesis:
// 10⁹ m) and, with it, no weight; its rows are skipped.
//
// Square-root form. The filter keeps a factor S with P = S Sᵀ, not P itself: the time update
// (Eq. 6.33) triangularises [(Φ S)ᵀ; √Q] by Householder QR, each scalar measurement step is
// Potter's update S ← S − γ K fᵀ (f = Sᵀcᵀ), algebraically Eq. 6.36–6.38. Why: right after the
// P = 10⁸·I reset of Eq. 6.39 the first marker coordinate has variance r ≈ 4·10⁻⁸ m², and the
// covariance update P − g gᵀ/s must cancel 10⁸ down to ≈ 10⁻⁸ — 16 digits, all of double
// precision. The covariance form (we had the Joseph form, expanded for a rank-one c, which
// rounds like P − g gᵀ/s) left P indefinite (smallest eigenvalue −3·10⁻⁸ after the first
// airborne frame of simulated throw 773 of `simulate --seed 1`); the airborne propagation grew
// that to −0.2 within 30 ms, c P cᵀ became ≈ −r, the gain 1.9·10⁴, and one 1 cm innovation
// moved ẑ_D by 23 cm. The factor needs only half the digits (10⁴ vs 2·10⁻⁴) and S Sᵀ is positive
// semi-definite by construction. covariance() returns S Sᵀ, formed after each step.
//
// Consistency gate: the update's normalised innovation squared, Σ ν²/s over the scalar steps
// (equal to νᵀ (C P⁻ Cᵀ + R)⁻¹ ν of the batch update), above ekf.max_nis rejects the whole
// update (ẑ⁻, P⁻ kept, kRejected, counted in rejected_updates()).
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
  kRejected,  ///< update() only: the innovation failed the ekf.max_nis gate; ẑ⁻, P⁻ kept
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
  /// Restarts a diverged airborne filter at time t [s] from a complete triple: the mean as in
  /// initialise() (position and axis angles fitted, velocity and rates 0), stage airborne,
  /// P = p_airborne·I (Eq. 6.39). The rejected-update count is kept. Real-time safe.
  void restart_airborne(const AssignedMarkers& complete, double t);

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
  /// Updates rejected by the ekf.max_nis gate since initialise().
  [[nodiscard]] int rejected_updates() const { return rejected_updates_; }
  /// Normalised innovation squared Σ ν²/s of the last update that used a marker [1].
  [[nodiscard]] double last_nis() const { return last_nis_; }
  /// The square-root factor S of P = S Sᵀ (lower triangular after a predict with Δt > 0).
  [[nodiscard]] const StateCovariance& covariance_factor() const { return S_; }

  /// Position and axis angles of a complete triple: [x_D, y_D, z_D, ϑ, ψ] via the axis
  /// e_zD = (r_B − r_F)/‖r_B − r_F‖ and r_D = r_F + l_D e_zD (Eq. 6.3, 6.10).
  [[nodiscard]] static DartState fit_complete(const AssignedMarkers& m, const model::DartParams& p);

 private:
  using SqrtStack = Eigen::Matrix<double, 2 * model::kDartStateDim, model::kDartStateDim>;

  [[nodiscard]] ObserverStatus diverged();
  void set_covariance(double variance);  ///< S = √variance·I
  void refresh_covariance();             ///< P = S Sᵀ
  /// S with S Sᵀ = Aᵀ A (Householder QR of A, which is overwritten). Real-time safe.
  static void triangularise(SqrtStack& A, StateCovariance& S);

  EkfParams params_;
  const model::DartModel& model_;
  bool initialised_ = false;
  FlightStage stage_ = FlightStage::kHandHeld;
  double t_ = 0.0;
  DartState z_ = DartState::Zero();
  StateCovariance S_ = StateCovariance::Identity();  ///< P = S Sᵀ
  StateCovariance P_ = StateCovariance::Identity();
  MarkerVector y_pred_ = MarkerVector::Zero();
  int complete_updates_ = 0;
  int rejected_updates_ = 0;
  double last_nis_ = 0.0;
};

}  // namespace dartcatch::tracking
