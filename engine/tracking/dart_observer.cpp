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
  P_ = params_.p_initial * StateCovariance::Identity();
  y_pred_.setZero();
  complete_updates_ = 0;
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
  P_ = params_.p_airborne * StateCovariance::Identity();
  complete_updates_ = 0;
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
    // Eq. 6.33 with Q[j] of Eq. 6.29 scaled to the actual Δt.
    const StateVector& q =
        stage_ == FlightStage::kAirborne ? params_.q_airborne : params_.q_handheld;
    P_ = Phi * P_ * Phi.transpose();
    P_.diagonal() += q * (dt * params_.nominal_rate);
    P_ = 0.5 * (P_ + P_.transpose()).eval();
    t_ = t;
  }
  if (!z_.allFinite() || !P_.allFinite() || model::DartModel::pitch_singular(z_)) {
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
  if (usable >= 2) ++complete_updates_;
  const DartState z_prior = z_;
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
      const DartState g = P_ * c.transpose();
      const double sv = c.dot(g) + var;
      if (!(sv > 0.0) || !std::isfinite(sv)) continue;
      const DartState k = g / sv;
      z_ += k * nu;
      // Joseph form: (I − k c) P (I − k c)ᵀ + var k kᵀ, expanded for a rank-one c.
      const double cpc = c.dot(g);
      P_ += -k * g.transpose() - g * k.transpose() + (cpc + var) * (k * k.transpose());
      P_ = 0.5 * (P_ + P_.transpose()).eval();
    }
  }
  if (!z_.allFinite() || !P_.allFinite() || model::DartModel::pitch_singular(z_)) {
    return diverged();
  }
  return used > 0 ? ObserverStatus::kOk : ObserverStatus::kNoMeasurement;
}

}  // namespace dartcatch::tracking
