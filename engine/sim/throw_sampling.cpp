#include "sim/throw_sampling.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dartcatch::sim {

using model::DartState;
using model::FlightStage;

ThrowSample sample_release(ThrowRng& rng, const ThrowerParams& tp) {
  ThrowSample s;
  // Separate statements: the draw order is part of what a seed means (z before y before x keeps
  // the seeds of the synthetic throws of earlier sessions).
  s.position.z() = rng.uniform(tp.release_z[0], tp.release_z[1]);
  s.position.y() = rng.symmetric(tp.release_y);
  s.position.x() = rng.symmetric(tp.release_x);
  s.speed = rng.uniform(tp.speed[0], tp.speed[1]);
  s.aim_point.y() = tp.aim_sigma * rng.normal();
  s.aim_point.x() = tp.aim_sigma * rng.normal();
  s.alpha_x = rng.symmetric(tp.angle_of_attack);
  s.alpha_y = rng.symmetric(tp.angle_of_attack);
  s.omega1 = tp.pitch_rate_mean + rng.symmetric(tp.pitch_rate_spread);
  s.omega2 = rng.symmetric(tp.yaw_rate_spread);
  return s;
}

DartState release_state(const ThrowSample& s, double el, double az) {
  DartState z = DartState::Zero();
  const Vec3 v =
      s.speed * Vec3(std::sin(az) * std::cos(el), std::sin(el), -std::cos(az) * std::cos(el));
  z.head<3>() = s.position;
  z.segment<3>(model::kVelX) = v;
  // Eq. 6.14 solved for the attitude: ϑ = α_x + atan2(ẏ, −ż), ψ = α_y + atan2(−ẋ, −ż).
  z[model::kPitch] = s.alpha_x + std::atan2(v.y(), -v.z());
  z[model::kYaw] = s.alpha_y + std::atan2(-v.x(), -v.z());
  z[model::kOmega1] = s.omega1;
  z[model::kOmega2] = s.omega2;
  return z;
}

DartState rk4_airborne(const model::DartModel& m, const DartState& z, double h) {
  const DartState k1 = m.derivative(z, FlightStage::kAirborne);
  const DartState k2 = m.derivative(z + 0.5 * h * k1, FlightStage::kAirborne);
  const DartState k3 = m.derivative(z + 0.5 * h * k2, FlightStage::kAirborne);
  const DartState k4 = m.derivative(z + h * k3, FlightStage::kAirborne);
  return z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

DartState integrate_airborne(const model::DartModel& m, DartState z, double duration,
                             double max_dt) {
  if (duration <= 0.0) return z;
  const int n = std::max(1, static_cast<int>(std::ceil(duration / max_dt)));
  const double h = duration / n;
  for (int i = 0; i < n; ++i) z = rk4_airborne(m, z, h);
  return z;
}

bool fly_to_board(const model::DartModel& m, const DartState& z0, double z_p, double dt,
                  double t_max, DartState* z_hit, double* t_hit) {
  auto height = [&](const DartState& s) { return m.tip(s).z() - z_p; };
  DartState z = z0;
  double t = 0.0;
  if (height(z) <= 0.0) {
    *z_hit = z;
    *t_hit = 0.0;
    return true;
  }
  while (t < t_max) {
    const DartState zn = rk4_airborne(m, z, dt);
    const double hn = height(zn);
    if (!zn.allFinite()) return false;
    if (hn <= 0.0) {
      DartState zs = zn;
      const double s = refine_crossing([&](double len) { return rk4_airborne(m, z, len); }, height,
                                       dt, height(z), hn, &zs);
      *z_hit = zs;
      *t_hit = t + s;
      return true;
    }
    z = zn;
    t += dt;
  }
  return false;
}

Aim aim_release(const model::DartModel& model, const ThrowSample& s, double z_p) {
  const double dist = s.position.z() - z_p;
  const double g = model.params().gravity;
  const double v2 = s.speed * s.speed;
  Aim aim;
  aim.elevation = 0.5 * std::asin(std::clamp(g * dist / v2, -1.0, 1.0)) +
                  std::atan2(s.aim_point.y() - s.position.y(), dist);
  aim.azimuth = std::atan2(s.aim_point.x() - s.position.x(), dist);
  constexpr double kAimDt = 2e-3;  // RK4: (ω h)⁴ ≈ 1e-6 per step at ω = 16 rad/s
  auto miss = [&](double e, double a, Vec2* m) {
    DartState hit;
    double t;
    if (!fly_to_board(model, release_state(s, e, a), z_p, kAimDt, 3.0, &hit, &t)) return false;
    *m = model.tip(hit).head<2>() - s.aim_point;
    return true;
  };
  // Chord-Newton on (elevation, azimuth): the Jacobian by forward differences once, then reused.
  Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
  for (int it = 0; it < 12; ++it) {
    Vec2 f;
    if (!miss(aim.elevation, aim.azimuth, &f)) break;
    if (f.norm() < 1e-7) break;
    if (it == 0) {
      constexpr double kH = 1e-5;
      Vec2 fe, fa;
      if (!miss(aim.elevation + kH, aim.azimuth, &fe) ||
          !miss(aim.elevation, aim.azimuth + kH, &fa)) {
        break;
      }
      J.col(0) = (fe - f) / kH;
      J.col(1) = (fa - f) / kH;
    }
    const Vec2 step = J.fullPivLu().solve(f);
    if (!step.allFinite()) break;
    aim.elevation -= std::clamp(step[0], -0.2, 0.2);
    aim.azimuth -= std::clamp(step[1], -0.2, 0.2);
  }
  return aim;
}

double speed_for_flight(const model::DartModel& model, ThrowSample s, double z_p,
                        double flight_time) {
  constexpr double kAimDt = 2e-3, kMaxSpeed = 30.0, kTol = 1e-6;
  const double dist = s.position.z() - z_p;
  if (!(flight_time > 0.0) || !(dist > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  // ln t of the aimed flight at speed v; false unless the aiming hits the aim point (0.1 mm)
  // with a release below 60° elevation (the thrower's own acceptance of a draw).
  constexpr double kAimTolerance = 1e-4, kMaxElevation = std::numbers::pi / 3.0;
  auto log_flight = [&](double v, double* lt) {
    s.speed = v;
    const Aim a = aim_release(model, s, z_p);
    DartState hit;
    double t = 0.0;
    if (!fly_to_board(model, release_state(s, a.elevation, a.azimuth), z_p, kAimDt, 3.0, &hit,
                      &t) ||
        !((model.tip(hit).head<2>() - s.aim_point).norm() < kAimTolerance) ||
        !(std::abs(a.elevation) < kMaxElevation)) {
      return false;
    }
    *lt = std::log(t);
    return true;
  };
  const double goal = std::log(flight_time);
  // Start above the chord speed (the chord speed itself may not carry the distance); the flight
  // at a speed that does not reach the aim point is not defined: such a step is halved back
  // towards the last speed that did.
  double x0 = std::log(1.5 * dist / flight_time), f0 = 0.0;
  if (!log_flight(std::exp(x0), &f0)) return std::numeric_limits<double>::quiet_NaN();
  f0 -= goal;
  double x1 = x0 - f0, f1 = 0.0;  // first step: t ∝ 1/v
  for (int it = 0; it < 24; ++it) {
    if (!(std::exp(x1) <= kMaxSpeed)) break;
    if (!log_flight(std::exp(x1), &f1)) {
      x1 = 0.5 * (x0 + x1);
      continue;
    }
    f1 -= goal;
    if (std::abs(std::expm1(f1)) * flight_time < kTol) return std::exp(x1);
    const double slope = (f1 - f0) / (x1 - x0);
    if (!(slope < 0.0)) break;  // the flight must shorten with speed
    x0 = x1;
    f0 = f1;
    x1 -= std::clamp(f1 / slope, -0.5, 0.5);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

Aim aim_sample(const model::DartModel& model, const ThrowerParams& tp, ThrowSample* s, double z_p) {
  if (tp.flight_time > 0.0) {
    const double v = speed_for_flight(model, *s, z_p, tp.flight_time);
    if (std::isfinite(v)) s->speed = v;
  }
  return aim_release(model, *s, z_p);
}

namespace {

/// Cubic Hermite from (p0, v0) to (p1, v1) over duration T; value and derivative at t ∈ [0, T].
void hermite(double p0, double v0, double p1, double v1, double T, double t, double* p, double* v) {
  const double s = std::clamp(t / T, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  *p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * T * v0 + (-2 * s3 + 3 * s2) * p1 +
       (s3 - s2) * T * v1;
  *v = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * T * v0 + (-6 * s2 + 6 * s) * p1 +
        (3 * s2 - 2 * s) * T * v1) /
       T;
}

}  // namespace

void HandMotion::sample(ThrowRng& rng, const ThrowerParams& tp) {
  for (std::size_t i = 0; i < 5; ++i) {
    amp_[i] = (i < 3 ? tp.aim_sway : tp.aim_sway_angle) * rng.uniform(0.5, 1.0);
    freq_[i] = rng.uniform(tp.aim_sway_frequency[0], tp.aim_sway_frequency[1]);
    phase_[i] = rng.uniform(0.0, 2 * std::numbers::pi);
  }
}

double HandMotion::sway(int i, double t, double* rate) const {
  const auto k = static_cast<std::size_t>(i);
  const double w = 2 * std::numbers::pi * freq_[k];
  *rate = amp_[k] * w * std::cos(w * t + phase_[k]);
  return amp_[k] * std::sin(w * t + phase_[k]);
}

void HandMotion::set_path(const DartState& z_r, double t_hold, double launch_duration,
                          const Vec3& start_offset, bool mirror_x) {
  if (mirror_x) {  // x and ψ sway the other way round
    amp_[0] = -std::abs(amp_[0]);
    amp_[4] = -std::abs(amp_[4]);
  }
  t_hold_ = t_hold;
  T_l_ = launch_duration;
  const Vec3 p_r = z_r.head<3>();
  const Vec3 p_start = p_r - z_r.segment<3>(model::kVelX) * (0.5 * T_l_) + start_offset;
  for (std::size_t i = 0; i < 3; ++i) {
    end_val_[i] = p_r[static_cast<int>(i)];
    end_rate_[i] = z_r[model::kVelX + static_cast<int>(i)];
  }
  end_val_[3] = z_r[model::kPitch];
  end_val_[4] = z_r[model::kYaw];
  end_rate_[3] = z_r[model::kOmega1];
  end_rate_[4] = z_r[model::kOmega2] / std::cos(z_r[model::kPitch]);
  rest_ = {p_start.x(), p_start.y(), p_start.z(), z_r[model::kPitch], z_r[model::kYaw]};
  for (int i = 0; i < 5; ++i) {
    sway(i, t_hold_, &start_rate_[static_cast<std::size_t>(i)]);  // the launch starts at rest_
  }
}

DartState HandMotion::state(double t) const {
  t = std::clamp(t, 0.0, t_hold_ + T_l_);
  std::array<double, 5> val{}, rate{};
  double dummy = 0.0;
  for (int i = 0; i < 5; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (t < t_hold_) {  // the sway is shifted so that it ends exactly at the rest pose
      val[k] = rest_[k] + sway(i, t, &rate[k]) - sway(i, t_hold_, &dummy);
    } else {
      hermite(rest_[k], start_rate_[k], end_val_[k], end_rate_[k], T_l_, t - t_hold_, &val[k],
              &rate[k]);
    }
  }
  DartState z = DartState::Zero();
  for (int i = 0; i < 3; ++i) {
    z[i] = val[static_cast<std::size_t>(i)];
    z[model::kVelX + i] = rate[static_cast<std::size_t>(i)];
  }
  z[model::kPitch] = val[3];
  z[model::kYaw] = val[4];
  z[model::kOmega1] = rate[3];                     // ω₁ = ϑ̇ (Eq. 6.7)
  z[model::kOmega2] = rate[4] * std::cos(val[3]);  // ω₂ = ψ̇ cos ϑ
  return z;
}

}  // namespace dartcatch::sim
