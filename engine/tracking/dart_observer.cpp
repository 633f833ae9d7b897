#include "tracking/dart_observer.hpp"

#include <algorithm>
#include <cmath>

namespace dartcatch::tracking {

using model::kDartStateDim;

DartObserver::DartObserver(const EkfParams& params, const model::DartModel& model)
    : params_(params), model_(model) {
  reset();
}

void DartObserver::reset() {
  initialised_ = false;
  stage_ = FlightStage::kHandHeld;
  t_ = 0.0;
  z_.setZero();
  set_covariance(params_.p_initial);
  y_pred_.setZero();
  complete_updates_ = 0;
  rejected_updates_ = 0;
  last_nis_ = 0.0;
}

void DartObserver::set_covariance(double variance) {
  S_ = std::sqrt(variance) * StateCovariance::Identity();
  P_ = variance * StateCovariance::Identity();
}

void DartObserver::refresh_covariance() {
  const StateCovariance P = S_ * S_.transpose();
  P_ = 0.5 * (P + P.transpose());  // exactly symmetric (a + b = b + a in IEEE arithmetic)
}

void DartObserver::triangularise(SqrtStack& A, StateCovariance& S) {
  // Householder QR of the 20×10 stack A = Q R, overwriting A; only R is kept: S = Rᵀ, so that
  // S Sᵀ = Rᵀ R = Aᵀ A. Plain loops over the fixed sizes (no Eigen temporaries, no allocation).
  constexpr int kRows = SqrtStack::RowsAtCompileTime;
  for (int j = 0; j < kDartStateDim; ++j) {
    double norm2 = 0.0;
    for (int i = j; i < kRows; ++i) norm2 += A(i, j) * A(i, j);
    const double norm = std::sqrt(norm2);
    if (norm == 0.0) continue;  // column already zero below the diagonal
    const double alpha = A(j, j) > 0.0 ? -norm : norm;
    // v = x − α e₁ (stored in column j); H = I − 2 v vᵀ / (vᵀ v), vᵀ v = 2 (‖x‖² − α x₀).
    const double vtv = 2.0 * (norm2 - alpha * A(j, j));
    A(j, j) -= alpha;
    for (int k = j + 1; k < kDartStateDim; ++k) {
      double dot = 0.0;
      for (int i = j; i < kRows; ++i) dot += A(i, j) * A(i, k);
      const double f = 2.0 * dot / vtv;
      for (int i = j; i < kRows; ++i) A(i, k) -= f * A(i, j);
    }
    A(j, j) = alpha;
  }
  for (int i = 0; i < kDartStateDim; ++i) {
    for (int j = 0; j < kDartStateDim; ++j) S(i, j) = j <= i ? A(j, i) : 0.0;
  }
}

DartState DartObserver::fit_complete(const AssignedMarkers& m, const model::DartParams& p) {
  DartState z = DartState::Zero();
  const Vec3 d = m.position[2] - m.position[0];
  const double len = d.norm();
  if (!(len > 0.0) || !d.allFinite()) return z;
  const Vec3 e = d / len;  // e_zD = [sin ψ cos ϑ, −sin ϑ, cos ψ cos ϑ] (Eq. 6.3)
  const double theta = std::asin(std::clamp(-e.y(), -1.0, 1.0));
  const double psi = std::atan2(e.x(), e.z());
  // Least-squares centre: mean of the three markers minus their mean offset along e (Eq. 6.10).
  const double mean_offset = (-p.l_D + (p.l_B - p.l_D) + (p.l_B - p.l_D + p.l_S)) / 3.0;
  const Vec3 centre = (m.position[0] + m.position[1] + m.position[2]) / 3.0 - mean_offset * e;
  z.head<3>() = centre;
  z[model::kPitch] = theta;
  z[model::kYaw] = psi;
  return z;
}

void DartObserver::initialise(const AssignedMarkers& complete, double t) {
  reset();
  z_ = fit_complete(complete, model_.params());
  t_ = t;
  initialised_ = true;
  y_pred_ = model_.markers(z_);
}

void DartObserver::switch_to_airborne() {
  stage_ = FlightStage::kAirborne;
  set_covariance(params_.p_airborne);
  complete_updates_ = 0;
}

void DartObserver::restart_airborne(const AssignedMarkers& complete, double t) {
  const int rejected = rejected_updates_;
  initialise(complete, t);
  rejected_updates_ = rejected;
  switch_to_airborne();
}

ObserverStatus DartObserver::diverged() {
  reset();
  return ObserverStatus::kDiverged;
}

ObserverStatus DartObserver::predict(double t) {
  if (!initialised_) return ObserverStatus::kNotInitialised;
  if (!std::isfinite(t)) return ObserverStatus::kTimeReversed;
  const double dt = t - t_;
  if (dt < 0.0) return ObserverStatus::kTimeReversed;
  if (dt > params_.max_dt) return ObserverStatus::kGap;
  if (dt > 0.0) {
    // (A) Φ = I + FΔt + ½(FΔt)² at ẑ⁺[j−1] (Eq. 6.31).
    const StateCovariance Fdt = model_.derivative_jacobian(z_, stage_) * dt;
    const StateCovariance Phi = StateCovariance::Identity() + Fdt + 0.5 * Fdt * Fdt;
    // (B) Heun step for the mean (Eq. 6.32 with a second-order transition function).
    const DartState k1 = model_.derivative(z_, stage_);
    const DartState k2 = model_.derivative(z_ + dt * k1, stage_);
    z_ += 0.5 * dt * (k1 + k2);
    // Eq. 6.33, P⁻ = Φ P⁺ Φᵀ + Q[j], with Q[j] of Eq. 6.29 scaled to the actual Δt, in square-
    // root form: the stack A = [(Φ S)ᵀ; √Q] has Aᵀ A = P⁻; its triangular factor is S⁻.
    const StateVector& q =
        stage_ == FlightStage::kAirborne ? params_.q_airborne : params_.q_handheld;
    SqrtStack A;
    A.topRows<kDartStateDim>() = (Phi * S_).transpose();
    A.bottomRows<kDartStateDim>() =
        (q * (dt * params_.nominal_rate)).cwiseSqrt().asDiagonal().toDenseMatrix();
    triangularise(A, S_);
    refresh_covariance();
    t_ = t;
  }
  if (!z_.allFinite() || !S_.allFinite() || model::DartModel::pitch_singular(z_)) {
    return diverged();
  }
  y_pred_ = model_.markers(z_);  // Eq. 6.34
  return ObserverStatus::kOk;
}

ObserverStatus DartObserver::update(const AssignedMarkers& markers) {
  if (!initialised_) return ObserverStatus::kNotInitialised;
  // (C) C = ∂h/∂z at ẑ⁻ (Eq. 6.35).
  const model::OutputJacobian C = model_.markers_jacobian(z_);
  int usable = 0;
  for (int s = 0; s < kNumDartMarkers; ++s) {
    const auto su = static_cast<std::size_t>(s);
    if (markers.present(s) && markers.position[su].allFinite() &&
        (markers.position[su] - y_pred_.segment<3>(3 * s)).norm() <= params_.max_innovation) {
      ++usable;
    }
  }
  if (usable == 0 || (usable < 2 && complete_updates_ < params_.complete_after_reset)) {
    return ObserverStatus::kNoMeasurement;
  }
  const DartState z_prior = z_;
  const StateCovariance S_prior = S_;
  double nis = 0.0;  // Σ ν²/s over the scalar steps = νᵀ (C P Cᵀ + R)⁻¹ ν of the batch update
  int used = 0;
  for (int s = 0; s < kNumDartMarkers; ++s) {
    const auto su = static_cast<std::size_t>(s);
    if (!markers.present(s)) continue;
    const Vec3& r = markers.position[su];
    const Vec3 innovation = r - y_pred_.segment<3>(3 * s);
    if (!r.allFinite() || innovation.norm() > params_.max_innovation) continue;  // missing
    // Eq. 6.28: variance R_mk·ρ_i (per-axis scaled); ρ_i from the source or the default.
    double rho = markers.residual[su];
    if (!(rho >= 0.0) || !std::isfinite(rho)) rho = params_.default_residual;
    rho = std::max(rho, params_.min_residual);
    ++used;
    for (int a = 0; a < 3; ++a) {
      const int row = 3 * s + a;
      const double var = params_.r_mk * rho * params_.axis_scale[a];
      const Eigen::Matrix<double, 1, kDartStateDim> c = C.row(row);
      // Sequential scalar update (D), Eq. 6.36–6.38; residual relative to the current estimate
      // of the linearised model: ν = y − ŷ − c (ẑ − ẑ⁻).
      const double nu = innovation[a] - c.dot(z_ - z_prior);
      // Potter's square-root form: with P = S Sᵀ and f = Sᵀ cᵀ, s = fᵀf + r (Eq. 6.36's
      // C P Cᵀ + R), K = S f / s, and S⁺ = S − γ K fᵀ with γ = 1 / (1 + √(r/s)) gives
      // S⁺ S⁺ᵀ = (I − K c) P (Eq. 6.38). s ≥ r > 0 and P⁺ = S⁺ S⁺ᵀ cannot lose definiteness.
      const DartState f = S_.transpose() * c.transpose();
      const double sv = f.squaredNorm() + var;
      if (!(sv > 0.0) || !std::isfinite(sv)) continue;
      const DartState k = S_ * f / sv;
      z_ += k * nu;
      S_ -= (1.0 / (1.0 + std::sqrt(var / sv))) * k * f.transpose();
      nis += nu * nu / sv;
    }
  }
  if (!z_.allFinite() || !S_.allFinite() || model::DartModel::pitch_singular(z_)) {
    return diverged();
  }
  if (used > 0 && params_.max_nis > 0.0 && nis > params_.max_nis) {
    // The markers contradict the prediction beyond its covariance: keep ẑ⁻, P⁻ (the frame is
    // not used) and count it; the tracker drops the track after T_lost without an accepted one.
    z_ = z_prior;
    S_ = S_prior;
    ++rejected_updates_;
    last_nis_ = nis;
    return ObserverStatus::kRejected;
  }
  last_nis_ = nis;
  refresh_covariance();
  if (used > 0 && usable >= 2) ++complete_updates_;
  return used > 0 ? ObserverStatus::kOk : ObserverStatus::kNoMeasurement;
}

}  // namespace dartcatch::tracking
