#pragma once
// The pieces of a seeded throw shared by sim::ThrowGenerator (offline synthetic throws from
// the estimator's own model) and sim::SimulatedThrower (the simulator's thrower with the true
// dart): the random source, the release sample (PARAMETERS.md "Throws"), the aiming of the
// release with the dart model (Eq. 6.21, tip of Eq. 6.40 on the plane z_p of Eq. 6.41), RK4 of
// the airborne model and the hand-held motion (aiming sway, Hermite launch).
//
// Everything here is free of allocation and exceptions (the aiming runs a bounded number of RK4
// steps); the draws happen in a fixed order so that a seed always gives the same throw.

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "common/types.hpp"
#include "model/dart_model.hpp"
#include "sim/synthetic_throw_params.hpp"

namespace dartcatch::sim {

/// mt19937_64 with one uniform and one normal distribution (the normal one keeps a cached
/// value, so all draws of a throw must go through the same object).
struct ThrowRng {
  std::mt19937_64 engine;
  std::uniform_real_distribution<double> u01{0.0, 1.0};
  std::normal_distribution<double> n01{0.0, 1.0};

  explicit ThrowRng(std::uint64_t seed = 0) : engine(seed) {}
  void seed(std::uint64_t s) {
    engine.seed(s);
    u01.reset();
    n01.reset();
  }
  double uniform() { return u01(engine); }                                     ///< U(0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }  ///< U(lo, hi)
  double symmetric(double a) { return uniform(-a, a); }                        ///< U(−a, a)
  double normal() { return n01(engine); }                                      ///< N(0, 1)
};

/// The random part of a release (before aiming): what ThrowerParams spreads.
struct ThrowSample {
  Vec3 position = Vec3::Zero();   ///< r_D at release [m]
  double speed = 0.0;             ///< ‖ṙ_D‖ [m/s]
  Vec2 aim_point = Vec2::Zero();  ///< aimed point (x, y) on the plane z_p [m]
  double alpha_x = 0.0;           ///< angle of attack about x' [rad] (Eq. 6.14)
  double alpha_y = 0.0;           ///< angle of attack about y [rad]
  double omega1 = 0.0;            ///< ω₁ [rad/s]
  double omega2 = 0.0;            ///< ω₂ [rad/s]
};

/// Draws a release sample (order: z, y, x, speed, aim y, aim x, α_x, α_y, ω₁, ω₂).
[[nodiscard]] ThrowSample sample_release(ThrowRng& rng, const ThrowerParams& tp);

/// The release state for a velocity direction (elevation above horizontal, azimuth towards +x),
/// the attitude from Eq. 6.14 solved for the angles: ϑ = α_x + atan2(ẏ, −ż),
/// ψ = α_y + atan2(−ẋ, −ż).
[[nodiscard]] model::DartState release_state(const ThrowSample& s, double elevation,
                                             double azimuth);

/// Elevation and azimuth [rad] of the release that makes `model` hit s.aim_point on z = z_p
/// (chord-Newton, ≤ 12 iterations from the ballistic guess).
struct Aim {
  double elevation = 0.0;
  double azimuth = 0.0;
};
[[nodiscard]] Aim aim_release(const model::DartModel& model, const ThrowSample& s, double z_p);

/// The release speed [m/s] at which `model`, released from s.position and aimed at s.aim_point
/// (aim_release), reaches z_p after `flight_time` [s]: secant iteration on ln v for
/// ln t(v) = ln T (t ≈ distance / v; gravity makes it steeper at low speed), from 1.5 × the
/// chord speed (s.position.z − z_p) / T, a step to a speed that cannot be aimed halved back,
/// ≤ 24 iterations, to |t − T| < 1 µs; at most 25 · 15 flights of ≤ 3 s of RK4. NaN if at some
/// iterate the aiming misses the aim point by 0.1 mm or more or needs 60° of elevation or more
/// (SimulatedThrower's acceptance of a draw), or the iteration does not converge: a flight the
/// thrower cannot produce from this release (too slow to carry the distance on the low arc, or
/// faster than 30 m/s).
[[nodiscard]] double speed_for_flight(const model::DartModel& model, ThrowSample s, double z_p,
                                      double flight_time);

/// aim_release() for a sample of `tp`: with tp.flight_time > 0, s->speed is first replaced by
/// speed_for_flight() (if that fails the drawn speed stays, and the aiming of the thrower tells
/// through its aim error). What sim::ThrowGenerator and sim::SimulatedThrower both aim with.
[[nodiscard]] Aim aim_sample(const model::DartModel& model, const ThrowerParams& tp, ThrowSample* s,
                             double z_p);

/// One RK4 step of the airborne model (Eq. 6.21).
[[nodiscard]] model::DartState rk4_airborne(const model::DartModel& m, const model::DartState& z,
                                            double h);
/// RK4 over `duration` in equal steps no longer than max_dt.
[[nodiscard]] model::DartState integrate_airborne(const model::DartModel& m, model::DartState z,
                                                  double duration, double max_dt);
/// Illinois regula falsi on a step length s ∈ [0, h] for the zero of height(step(s)), given
/// ha = height(step(0)) > 0 and hb = height(step(h)) ≤ 0 (≤ 60 iterations, |height| < 1e-13).
/// Returns s; *at = step(s). Used for the tip meeting a plane within one RK4 step.
template <class State, class Step, class Height>
double refine_crossing(const Step& step, const Height& height, double h, double ha, double hb,
                       State* at) {
  double a = 0.0, b = h, s = b;
  int side = 0;
  for (int it = 0; it < 60; ++it) {
    s = b - hb * (b - a) / (hb - ha);
    *at = step(s);
    const double hs = height(*at);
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
  return s;
}

/// Airborne flight (RK4, step dt) until the tip reaches z_p, the crossing refined by Illinois
/// regula falsi on the step length; the state and time [s after z0] then. False if the tip does
/// not arrive within t_max or the state diverges.
bool fly_to_board(const model::DartModel& m, const model::DartState& z0, double z_p, double dt,
                  double t_max, model::DartState* z_hit, double* t_hit);

/// The hand-held phase: an aiming sway s_i(t) = A_i sin(2π f_i t + φ_i) of x, y, z, ϑ, ψ, shifted
/// so that it ends at the launch start, then a cubic Hermite launch of launch_duration into the
/// release state (the launch starts where a constant acceleration from rest to v_r would,
/// optionally offset). ω₁ = ϑ̇, ω₂ = ψ̇ cos ϑ (Eq. 6.7).
class HandMotion {
 public:
  /// Draws the sway (per axis: amplitude, frequency, phase).
  void sample(ThrowRng& rng, const ThrowerParams& tp);
  /// Fixes the path: the sway lasts t_hold [s], the launch T_l [s] ends in z_release; the launch
  /// starts at p_r − v_r T_l / 2 + start_offset. `mirror_x` flips the sway of x and ψ.
  void set_path(const model::DartState& z_release, double t_hold, double launch_duration,
                const Vec3& start_offset = Vec3::Zero(), bool mirror_x = false);
  /// The state at t [s] after the start of the hand-held phase (clamped to [0, t_hold + T_l]).
  [[nodiscard]] model::DartState state(double t) const;
  [[nodiscard]] double duration() const { return t_hold_ + T_l_; }

 private:
  double sway(int i, double t, double* rate) const;
  std::array<double, 5> amp_{}, freq_{}, phase_{};
  std::array<double, 5> rest_{}, start_rate_{}, end_val_{}, end_rate_{};
  double t_hold_ = 0.0, T_l_ = 0.1;
};

}  // namespace dartcatch::sim
