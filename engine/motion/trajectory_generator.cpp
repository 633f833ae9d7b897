#include "motion/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dartcatch::motion {
namespace {

// Below these the unfiltered state is "at the set-point" / "at rest" and is snapped exactly
// (the exact tests `l̂_r = 0`, `v̂ = 0` of Algorithm 4.1 are never met after rounding).
// 1e-12 m is far below anything a cable robot resolves; the velocity threshold only has to
// catch the rounding residue of the two-sample termination (~1e-16 m/s).
constexpr double kSnapDistance = 1e-12;  // [m] or [rad]
constexpr double kSnapSpeed = 1e-9;      // [m/s] or [rad/s]
// The switching-sample blend (see plan_acceleration) runs only if braking would use less than
// (1 − gap)·a_max, and for at most this many evaluations of Eq. 4.34.
constexpr double kBlendMinGap = 1e-4;
constexpr int kBlendIterations = 12;

// Damping α of Eq. 4.27 with the ERRATA guard: α = 1 when not approaching (v̂_r ≤ 0).
double damping(double speed, double v_r) {
  if (!(v_r > 0.0)) return 1.0;
  return std::min(speed / (6.0 * v_r), 1.0);
}

Vec2 limit_norm(const Vec2& a, double a_max) {  // Eq. 4.26
  const double n = a.norm();
  return n > a_max ? Vec2(a * (a_max / n)) : a;
}

}  // namespace

OtgCase plan_acceleration(PlanarState& s, const Vec2& target, double v_max, double a_max,
                          double ts) {
  const Vec2 d = target - s.r;
  const double l = d.norm();  // l̂_r
  const double speed = s.v.norm();

  // Set-point reached (Algorithm 4.1, `l̂_r = 0 ∧ v̂ = 0`): snap exactly.
  if (l <= kSnapDistance && speed <= kSnapSpeed) {
    s.r = target;
    s.v.setZero();
    s.a.setZero();
    return OtgCase::kAtRest;
  }

  // Step VI, widened to two samples: if (r̂, v̂) can be brought to (r_set, 0) exactly in two
  // ZOH steps with ‖â‖ ≤ a_max, do it (deadbeat). From r + 2vT + (3/2 a₀ + 1/2 a₁)T² = r_set
  // and v + (a₀ + a₁)T = 0:  a₀ = (r_set − r − 2vT)/T² + v/(2T),  a₁ = −v/T − a₀.
  // This lands on the set-point up to rounding instead of the position jump of up to
  // 3/2 a_max T² that Eq. 4.35 plus snapping leaves; it can only trigger within two samples of
  // rest (it needs ‖v̂‖ ≤ 2 a_max T), so it never costs time.
  {
    const Vec2 a0 = (d - 2.0 * ts * s.v) / (ts * ts) + s.v / (2.0 * ts);
    const Vec2 a1 = -s.v / ts - a0;
    if (a0.norm() <= a_max && a1.norm() <= a_max) {
      s.a = a0;
      return OtgCase::kTermination;
    }
  }

  // I.) Local coordinate system (Eq. 4.7).
  if (l <= kSnapDistance) {
    // On the set-point but moving (Algorithm 4.1 would take e_r = v̂/‖v̂‖ and divide by l̂_r = 0):
    // brake straight against the velocity; the regular law takes over in the next sample.
    s.a = limit_norm(-s.v / ts, a_max);
    return OtgCase::kBraking;
  }
  const Vec2 e_r = d / l;
  const double v_r = s.v.dot(e_r);
  // e_⊥ ⊥ e_r exactly (a 90° turn, not v̂ − v̂_r e_r normalised, which loses orthogonality
  // when v̂ is almost parallel to e_r), oriented so that v̂_⊥ = v̂·e_⊥ ≥ 0.
  Vec2 e_perp(-e_r.y(), e_r.x());
  double v_perp = s.v.dot(e_perp);
  if (v_perp < 0.0) {
    e_perp = -e_perp;
    v_perp = -v_perp;
  }

  // III.) Acceleration case (I): Eq. 4.22 (rationalised: a²/(q + √(a² + q²)) avoids the
  // cancellation of −q + √(a² + q²) for large q) and Eq. 4.23.
  const double alpha1 = damping(speed, v_r);
  const double q = v_perp * v_perp / (4.0 * l * alpha1 * alpha1);
  const double a_r1 = a_max * a_max / (q + std::sqrt(a_max * a_max + q * q));
  const double a_perp1 = -std::sqrt(std::max(a_max * a_max - a_r1 * a_r1, 0.0));
  Vec2 a = a_perp1 * e_perp + a_r1 * e_r;  // Eq. 4.30

  // IV.) Velocity limit, Eq. 4.28/4.29: keep â_⊥, reduce â_r so that ‖v̂[k+1]‖ = v_max.
  if ((s.v + a * ts).norm() > v_max) {
    const Vec2 p = s.v + a_perp1 * ts * e_perp;
    const double pe = p.dot(e_r);
    const double slack = v_max * v_max - p.squaredNorm();
    const double disc = pe * pe + slack;
    double a_r;
    if (disc < 0.0) {
      a_r = -pe / ts;  // cannot reach the circle (only if ‖v̂‖ > v_max already): closest point
    } else if (pe > 0.0) {
      a_r = slack / (pe + std::sqrt(disc)) / ts;  // = (−pe + √disc)/T without cancellation
    } else {
      a_r = (-pe + std::sqrt(disc)) / ts;
    }
    a = limit_norm(a_perp1 * e_perp + a_r * e_r, a_max);
  }

  // V.) Switching: can case (II) still brake in the next sample if `a` is used now?
  // Returns ‖â_d,2[k+1]‖ of Eq. 4.34 (0 if the braking case does not apply) and α₂.
  auto braking_need = [&](const Vec2& a_try, double& alpha2) {
    const Vec2 v1 = s.v + a_try * ts;                        // Eq. 4.31
    const Vec2 r1 = s.r + s.v * ts + 0.5 * a_try * ts * ts;  // Eq. 4.32
    const Vec2 d1 = target - r1;
    const double l1 = d1.norm();
    alpha2 = 1.0;
    if (l1 <= kSnapDistance) {  // would sit on the set-point with speed: overshoot
      return v1.norm() > kSnapSpeed ? std::numeric_limits<double>::infinity() : 0.0;
    }
    // `a_try` would carry the trajectory past the set-point radially within this sample (beyond
    // the line through r_set normal to e_r): an overshoot that Eq. 4.34 cannot see when
    // l̂_r[k+1] is not small (v̂_r[k+1] < 0 then). Treat it as "must brake now".
    if (d1.dot(e_r) <= 0.0) return std::numeric_limits<double>::infinity();
    const Vec2 e_r1 = d1 / l1;
    const double v_r1 = v1.dot(e_r1);
    if (v_r1 <= 0.0) return 0.0;  // receding at k+1: no braking needed (ERRATA, Eq. 4.27)
    const double v_perp1 = (v1 - v_r1 * e_r1).norm();
    alpha2 = damping(v1.norm(), v_r1);
    return v_r1 / (2.0 * l1) *  // Eq. 4.34
           std::sqrt(v_perp1 * v_perp1 / (alpha2 * alpha2) + v_r1 * v_r1);
  };
  double alpha2 = 1.0;
  // Braking only while approaching (v̂_r > 0): the ERRATA guard of Eq. 4.27; moving away, case
  // (I) already decelerates the radial motion.
  if (v_r > 0.0 && braking_need(a, alpha2) > a_max) {
    // Braking case (II): Eq. 4.25 and Eq. 4.17 with the ERRATA sign (decelerate along e_r),
    // limited by Eq. 4.26.
    const double a_perp2 = -v_perp * v_r / (2.0 * l * alpha2);
    const double a_r2 = -v_r * v_r / (2.0 * l);
    const Vec2 a_brake_raw = a_perp2 * e_perp + a_r2 * e_r;
    const Vec2 a_brake = limit_norm(a_brake_raw, a_max);
    // Switching sample (our addition, objective O3): braking now with ‖â‖ < a_max, as Alg. 4.1
    // does in the first braking sample, wastes deceleration (≈3–4 samples on the 0.1 m move).
    // Instead blend â = (1−s)·â_brake + s·â_(I) with the largest s for which braking at k+1
    // stays within a_max: f(s) = need(â(s)) − a_max, f(0) ≤ 0 < f(1), solved by the Illinois
    // variant of regula falsi (bracketing, superlinear), at most kBlendIterations evaluations and
    // only in such samples. Convex in â: ‖â‖ ≤ a_max and the velocity limit hold for every s.
    if (a_brake_raw.norm() < a_max * (1.0 - kBlendMinGap)) {
      double dummy = 1.0;
      double lo = 0.0;
      double f_lo = braking_need(a_brake, dummy) - a_max;
      double hi = 1.0;
      double f_hi = braking_need(a, dummy) - a_max;
      if (f_lo <= 0.0 && std::isfinite(f_hi)) {
        int side = 0;
        for (int i = 0; i < kBlendIterations && hi - lo > 1e-9; ++i) {
          const double mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
          const double f_mid = braking_need((1.0 - mid) * a_brake + mid * a, dummy) - a_max;
          if (f_mid <= 0.0) {
            lo = mid;
            f_lo = f_mid;
            if (side == -1) f_hi *= 0.5;
            side = -1;
          } else {
            hi = mid;
            f_hi = f_mid;
            if (side == 1) f_lo *= 0.5;
            side = 1;
          }
        }
      } else if (f_lo <= 0.0) {  // f(1) = ∞ (would pass the set-point): plain bisection
        for (int i = 0; i < kBlendIterations; ++i) {
          const double mid = 0.5 * (lo + hi);
          if (braking_need((1.0 - mid) * a_brake + mid * a, dummy) <= a_max) {
            lo = mid;
          } else {
            hi = mid;
          }
        }
      }
      s.a = (1.0 - lo) * a_brake + lo * a;
    } else {
      s.a = a_brake;
    }
    return OtgCase::kBraking;
  }

  // Step VI of the thesis (Eq. 4.35) as the last resort when the deadbeat above is infeasible.
  // At rest but off the set-point (where Algorithm 4.1 snaps r̂ to r_set, a jump of up to
  // 3/2 a_max T²) we let case (I) start instead: one sample later the deadbeat above is feasible
  // (shown in docs/trajectory-generator.md), so the set-point is reached without any jump.
  if (speed > kSnapSpeed && speed <= a_max * ts && l <= 1.5 * a_max * ts * ts) {
    s.a = -s.v / ts;
    return OtgCase::kTermination;
  }
  s.a = a;
  return OtgCase::kAcceleration;
}

namespace {

// Step 1 of Algorithm 4.1: exact integration of the zero-order-held â (Eq. 4.4/4.5).
void integrate(PlanarState& s, double ts) {
  s.r += s.v * ts + 0.5 * s.a * ts * ts;
  s.v += s.a * ts;
}

}  // namespace

TrajectoryGenerator::TrajectoryGenerator(const MotionParams& params) {
  validate_motion_params(params);  // throws std::invalid_argument
  apply_params(params, make_jerk_filter_coefficients(params));
  reset(TrajectoryPoint{});
}

void TrajectoryGenerator::apply_params(const MotionParams& params,
                                       const JerkFilterCoefficients& coefficients) {
  params_ = params;
  filter_.configure(coefficients, out_);
}

void TrajectoryGenerator::reset(const TrajectoryPoint& state) {
  const TrajectoryPoint u = filter_.reset_to_output(state, params_.sample_time);
  translation_.r = u.position.head<2>();
  translation_.v = u.velocity.head<2>();
  translation_.a = u.acceleration.head<2>();
  rotation_.r = Vec2(u.position(2), 0.0);
  rotation_.v = Vec2(u.velocity(2), 0.0);
  rotation_.a = Vec2(u.acceleration(2), 0.0);
  out_ = state;
  last_target_ = state.position;
  const bool rest = state.velocity.isZero(0.0) && state.acceleration.isZero(0.0);
  translation_case_ = rest ? OtgCase::kAtRest : OtgCase::kAcceleration;
  rotation_case_ = translation_case_;
}

OtgStatus TrajectoryGenerator::step(const Pose& target, TrajectoryPoint& out) {
  const bool valid = target.allFinite();
  if (valid) last_target_ = target;

  // Live parameters: only when the output rests exactly on the set-point (no jump possible).
  if (pending_valid_ && filter_.settled() && translation_case_ == OtgCase::kAtRest &&
      rotation_case_ == OtgCase::kAtRest && out_.position == last_target_) {
    apply_params(pending_, pending_coefficients_);
    pending_valid_ = false;
  }

  const double ts = params_.sample_time;
  integrate(translation_, ts);
  integrate(rotation_, ts);
  translation_case_ = plan_acceleration(translation_, last_target_.head<2>(), params_.limits.v_max,
                                        params_.limits.a_max, ts);
  rotation_case_ = plan_acceleration(rotation_, Vec2(last_target_(2), 0.0),
                                     params_.limits.omega_max, params_.limits.omega_dot_max, ts);
  TrajectoryPoint u;
  u.position << translation_.r, rotation_.r(0);
  u.velocity << translation_.v, rotation_.v(0);
  u.acceleration << translation_.a, rotation_.a(0);
  filter_.step(u, out_);
  out = out_;
  if (!valid) return OtgStatus::kInvalidTarget;
  const bool finished = translation_case_ == OtgCase::kAtRest &&
                        rotation_case_ == OtgCase::kAtRest && filter_.settled();
  return finished ? OtgStatus::kFinished : OtgStatus::kWorking;
}

bool TrajectoryGenerator::stage(const MotionParams& params,
                                const JerkFilterCoefficients& coefficients) {
  if (params.sample_time != params_.sample_time) return false;
  pending_coefficients_ = coefficients;
  pending_ = params;
  pending_valid_ = true;
  return true;
}

bool TrajectoryGenerator::request_params(const MotionParams& params, std::string* error) {
  try {
    if (params.sample_time != params_.sample_time) {
      throw std::invalid_argument(
          "motion parameter 'sample_time' cannot change while running (it is the controller's)");
    }
    validate_motion_params(params);
    pending_coefficients_ = make_jerk_filter_coefficients(params);
    pending_ = params;
    pending_valid_ = true;
    return true;
  } catch (const std::exception& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
}

TrajectoryPoint TrajectoryGenerator::unfiltered() const {
  TrajectoryPoint u;
  u.position << translation_.r, rotation_.r(0);
  u.velocity << translation_.v, rotation_.v(0);
  u.acceleration << translation_.a, rotation_.a(0);
  return u;
}

}  // namespace dartcatch::motion
