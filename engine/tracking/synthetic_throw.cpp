#include "tracking/synthetic_throw.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace dartcatch::tracking {
namespace {

using model::DartState;
using model::FlightStage;

DartState rk4(const model::DartModel& m, const DartState& z, double h) {
  const DartState k1 = m.derivative(z, FlightStage::kAirborne);
  const DartState k2 = m.derivative(z + 0.5 * h * k1, FlightStage::kAirborne);
  const DartState k3 = m.derivative(z + 0.5 * h * k2, FlightStage::kAirborne);
  const DartState k4 = m.derivative(z + h * k3, FlightStage::kAirborne);
  return z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

DartState integrate(const model::DartModel& m, DartState z, double duration, double max_dt) {
  if (duration <= 0.0) return z;
  const int n = std::max(1, static_cast<int>(std::ceil(duration / max_dt)));
  const double h = duration / n;
  for (int i = 0; i < n; ++i) z = rk4(m, z, h);
  return z;
}

/// Airborne flight until the tip reaches z_p; the impact state and time.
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
    const DartState zn = rk4(m, z, dt);
    const double hn = height(zn);
    if (!zn.allFinite()) return false;
    if (hn <= 0.0) {
      // Illinois regula falsi on the step length.
      double a = 0.0, b = dt, ha = height(z), hb = hn;
      DartState zs = zn;
      double s = b;
      int side = 0;
      for (int it = 0; it < 60; ++it) {
        s = b - hb * (b - a) / (hb - ha);
        zs = rk4(m, z, s);
        const double hs = height(zs);
        if (std::abs(hs) < 1e-13) break;
        if ((hs > 0.0) == (ha > 0.0)) {
          a = s;
          ha = hs;
          if (side == -1) hb *= 0.5;
          side = -1;
        } else {
          b = s;
          hb = hs;
          if (side == +1) ha *= 0.5;
          side = +1;
        }
      }
      *z_hit = zs;
      *t_hit = t + s;
      return true;
    }
    z = zn;
    t += dt;
  }
  return false;
}

struct Hermite {
  // Cubic Hermite from (p0, v0) to (p1, v1) over duration T; value and derivative at t ∈ [0, T].
  static void eval(double p0, double v0, double p1, double v1, double T, double t, double* p,
                   double* v) {
    const double s = std::clamp(t / T, 0.0, 1.0);
    const double s2 = s * s, s3 = s2 * s;
    *p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * T * v0 + (-2 * s3 + 3 * s2) * p1 +
         (s3 - s2) * T * v1;
    *v = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * T * v0 + (-6 * s2 + 6 * s) * p1 +
          (3 * s2 - 2 * s) * T * v1) /
         T;
  }
};

}  // namespace

bool simulate_impact(const model::DartModel& model, const DartState& z0, double z_p, double dt,
                     double t_max, Vec2* impact, double* t_impact) {
  DartState hit;
  if (!fly_to_board(model, z0, z_p, dt, t_max, &hit, t_impact)) return false;
  *impact = model.tip(hit).head<2>();
  return true;
}

ThrowGenerator::ThrowGenerator(const model::DartModel& model, const CameraParams& camera,
                               const ThrowerParams& thrower, double board_z)
    : model_(model), camera_(camera), thrower_(thrower), board_z_(board_z) {}

SyntheticThrow ThrowGenerator::generate(std::uint64_t seed, const Vec3* extra_dart) const {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  auto sym = [&](double a) { return uni(-a, a); };
  std::normal_distribution<double> n01(0.0, 1.0);
  const ThrowerParams& tp = thrower_;
  constexpr double kPi = std::numbers::pi;

  // --- release state, aimed at a point around the bull ----------------------------------------
  SyntheticThrow out;
  const Vec3 p_r(sym(tp.release_x), sym(tp.release_y), uni(tp.release_z[0], tp.release_z[1]));
  const double speed = uni(tp.speed[0], tp.speed[1]);
  out.aim_point = Vec2(tp.aim_sigma * n01(rng), tp.aim_sigma * n01(rng));
  const double alpha_x = sym(tp.angle_of_attack), alpha_y = sym(tp.angle_of_attack);
  const double omega1 = tp.pitch_rate_mean + sym(tp.pitch_rate_spread);
  const double omega2 = sym(tp.yaw_rate_spread);
  auto release = [&](double el, double az) {
    DartState z = DartState::Zero();
    const Vec3 v =
        speed * Vec3(std::sin(az) * std::cos(el), std::sin(el), -std::cos(az) * std::cos(el));
    z.head<3>() = p_r;
    z.segment<3>(3) = v;
    // Eq. 6.14 solved for the attitude: ϑ = α_x + atan2(ẏ, −ż), ψ = α_y + atan2(−ẋ, −ż).
    z[model::kPitch] = alpha_x + std::atan2(v.y(), -v.z());
    z[model::kYaw] = alpha_y + std::atan2(-v.x(), -v.z());
    z[model::kOmega1] = omega1;
    z[model::kOmega2] = omega2;
    return z;
  };
  const double dist = p_r.z() - board_z_;
  const double g = model_.params().gravity;
  double el = 0.5 * std::asin(std::clamp(g * dist / (speed * speed), -1.0, 1.0)) +
              std::atan2(out.aim_point.y() - p_r.y(), dist);
  double az = std::atan2(out.aim_point.x() - p_r.x(), dist);
  constexpr double kAimDt = 2e-3;  // RK4: (ω h)⁴ ≈ 1e-6 per step at ω = 16 rad/s
  auto miss = [&](double e, double a, Vec2* m) {
    Vec2 hit;
    double t;
    if (!simulate_impact(model_, release(e, a), board_z_, kAimDt, 3.0, &hit, &t)) return false;
    *m = hit - out.aim_point;
    return true;
  };
  // Chord-Newton on (elevation, azimuth): the Jacobian by forward differences once, then reused.
  Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
  for (int it = 0; it < 12; ++it) {
    Vec2 f;
    if (!miss(el, az, &f)) break;
    if (f.norm() < 1e-7) break;
    if (it == 0) {
      constexpr double kH = 1e-5;
      Vec2 fe, fa;
      if (!miss(el + kH, az, &fe) || !miss(el, az + kH, &fa)) break;
      J.col(0) = (fe - f) / kH;
      J.col(1) = (fa - f) / kH;
    }
    const Vec2 step = J.fullPivLu().solve(f);
    if (!step.allFinite()) break;
    el -= std::clamp(step[0], -0.2, 0.2);
    az -= std::clamp(step[1], -0.2, 0.2);
  }
  out.elevation = el;
  const DartState z_r = release(el, az);
  out.release_state = z_r;

  // --- timeline ----------------------------------------------------------------------------
  const double frame_dt = 1.0 / camera_.rate;
  const double t0 = 1000.0 + u01(rng) * frame_dt;  // the monotonic clock does not start at 0
  const double t_hold = uni(tp.handheld_duration[0], tp.handheld_duration[1]);
  const double T_l = tp.launch_duration;
  const double t_launch = t0 + t_hold;
  out.release_time = t_launch + T_l;
  DartState z_hit;
  double t_fly = 0.0;
  constexpr double kTruthDt = 2.5e-4;
  if (!fly_to_board(model_, z_r, board_z_, kTruthDt, 3.0, &z_hit, &t_fly)) {
    t_fly = 3.0;
    z_hit = integrate(model_, z_r, t_fly, kTruthDt);
  }
  out.impact_time = out.release_time + t_fly;
  out.impact_point = model_.tip(z_hit).head<2>();

  // Aiming sway: s(t) = A sin(2πft + φ), per position axis and per angle.
  std::array<double, 5> amp{}, freq{}, phase{};
  for (int i = 0; i < 5; ++i) {
    amp[static_cast<std::size_t>(i)] = (i < 3 ? tp.aim_sway : tp.aim_sway_angle) * uni(0.5, 1.0);
    freq[static_cast<std::size_t>(i)] = uni(tp.aim_sway_frequency[0], tp.aim_sway_frequency[1]);
    phase[static_cast<std::size_t>(i)] = uni(0.0, 2 * kPi);
  }
  auto sway = [&](int i, double t, double* v) {
    const auto k = static_cast<std::size_t>(i);
    const double w = 2 * kPi * freq[k];
    *v = amp[k] * w * std::cos(w * t + phase[k]);
    return amp[k] * std::sin(w * t + phase[k]);
  };
  // The launch starts where a constant acceleration from rest to v_r would.
  const Vec3 p_start = p_r - z_r.segment<3>(3) * (0.5 * T_l);
  std::array<double, 5> start_val{}, start_rate{}, end_val{}, end_rate{};
  for (int i = 0; i < 3; ++i) {
    end_val[static_cast<std::size_t>(i)] = p_r[i];
    end_rate[static_cast<std::size_t>(i)] = z_r[model::kVelX + i];
  }
  end_val[3] = z_r[model::kPitch];
  end_val[4] = z_r[model::kYaw];
  end_rate[3] = z_r[model::kOmega1];
  end_rate[4] = z_r[model::kOmega2] / std::cos(z_r[model::kPitch]);
  const std::array<double, 5> rest{p_start.x(), p_start.y(), p_start.z(), z_r[model::kPitch],
                                   z_r[model::kYaw]};
  double dummy = 0.0;
  for (int i = 0; i < 5; ++i) {
    const auto k = static_cast<std::size_t>(i);
    start_val[k] = rest[k];  // sway is shifted so that it ends exactly at the rest pose
    sway(i, t_hold, &start_rate[k]);
  }
  auto handheld_state = [&](double t) {  // t relative to t0
    std::array<double, 5> val{}, rate{};
    for (int i = 0; i < 5; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (t < t_hold) {
        val[k] = rest[k] + sway(i, t, &rate[k]) - sway(i, t_hold, &dummy);
      } else {
        Hermite::eval(start_val[k], start_rate[k], end_val[k], end_rate[k], T_l, t - t_hold,
                      &val[k], &rate[k]);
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
  };

  // --- frames ------------------------------------------------------------------------------
  const double t_end = out.impact_time + tp.after_impact;
  const double p_miss = camera_.missing_probability;
  const double p_leave = 1.0 / camera_.missing_mean_burst;
  const double p_enter = p_miss >= 1.0 ? 1.0 : p_miss * p_leave / (1.0 - p_miss);
  std::array<bool, 6> missing{};  // 3 markers of the thrown dart + 3 of the extra dart
  DartState z_extra = DartState::Zero();
  if (extra_dart != nullptr) z_extra.head<3>() = *extra_dart;
  const model::MarkerVector y_extra = model_.markers(z_extra);

  DartState z_air = z_r;
  double t_air = out.release_time;
  double last_arrival = -1e300;
  std::int64_t frame_no = 0;
  for (double t = t0; t <= t_end; t = t0 + static_cast<double>(++frame_no) * frame_dt) {
    TruthSample truth{};
    truth.t = t;
    if (t < out.release_time) {
      truth.z = handheld_state(t - t0);
      truth.stage = FlightStage::kHandHeld;
    } else if (t < out.impact_time) {
      z_air = integrate(model_, z_air, t - t_air, kTruthDt);
      t_air = t;
      truth.z = z_air;
      truth.stage = FlightStage::kAirborne;
    } else {
      truth.z = z_hit;
      truth.z.segment<3>(3).setZero();
      truth.z.tail<2>().setZero();
      truth.stage = FlightStage::kAirborne;
    }
    CameraFrame f;
    f.frame_number = frame_no;
    f.capture_time_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    double arrival =
        t + uni(camera_.latency_min, camera_.latency_max) + camera_.latency_jitter * n01(rng);
    arrival = std::max({arrival, t + camera_.latency_min, last_arrival});
    last_arrival = arrival;
    f.arrival_time_ns = static_cast<std::int64_t>(std::llround(arrival * 1e9));
    const model::MarkerVector y = model_.markers(truth.z);
    auto add_marker = [&](const Vec3& r) {
      RawMarker m;
      m.position = r + Vec3(camera_.noise_sigma.x() * n01(rng), camera_.noise_sigma.y() * n01(rng),
                            camera_.noise_sigma.z() * n01(rng));
      m.residual = camera_.residual_scale * (0.5 + u01(rng));
      m.flags = kMarkerHasResidual;
      f.add(m);
    };
    for (int i = 0; i < (extra_dart != nullptr ? 6 : 3); ++i) {
      bool& miss_i = missing[static_cast<std::size_t>(i)];
      miss_i = miss_i ? (u01(rng) >= p_leave) : (u01(rng) < p_enter);
      if (miss_i) continue;
      add_marker(i < 3 ? Vec3(y.segment<3>(3 * i)) : Vec3(y_extra.segment<3>(3 * (i - 3))));
    }
    const int ghosts = static_cast<int>(std::floor(uni(0.0, camera_.ghosts_max + 1.0 - 1e-12)));
    for (int k = 0; k < ghosts; ++k) {
      RawMarker m;
      for (int a = 0; a < 3; ++a) m.position[a] = uni(camera_.ghost_min[a], camera_.ghost_max[a]);
      m.residual = camera_.residual_scale * (0.5 + u01(rng));
      m.flags = kMarkerHasResidual;
      f.add(m);
    }
    for (int i = f.count - 1; i > 0; --i) {  // the source's order means nothing
      const int j = static_cast<int>(std::floor(u01(rng) * (i + 1)));
      std::swap(f.markers[static_cast<std::size_t>(i)],
                f.markers[static_cast<std::size_t>(std::min(j, i))]);
    }
    out.frames.push_back(f);
    out.truth.push_back(truth);
  }
  return out;
}

}  // namespace dartcatch::tracking
