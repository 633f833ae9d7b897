// Property tests of the OTG (thesis Problem 4.1, Objectives 4.1, Algorithm 4.1 with ERRATA):
// seeded sweeps of thousands of random scenarios (random start position, start velocity up to
// v_max, set-points, a set-point jump mid-motion, random limits) plus rapidcheck properties
// that shrink a failure to a small input. Every failure prints the scenario.
//
// What is asserted, per sample k (unfiltered r̂, v̂, â; filtered r, v, a; T = T_s):
//  L1  ‖v̂‖ ≤ v_max, ‖â‖ ≤ a_max, |ω̂| ≤ ω_max, |ω̂̇| ≤ ω̇_max          (rel. tol. 1e-9)
//  L2  the same for the filtered output (both filters average with non-negative weights)
//  J   ‖a[k] − a[k−1]‖ / T ≤ J_max: FIR 2 a_max/(N T) (= 2 j_step, reversal from −a to +a);
//      IIR (a_max/T)·Σ|h[i] − h[i−1]| from the discrete impulse response h
//  C   continuity across set-point changes: r[k+1] = r[k] + v[k]T + ½a[k]T² and
//      v[k+1] = v[k] + a[k]T within 1e-9 m, 1e-9 m/s (the same recurrences as Eq. 4.4/4.5),
//      for the unfiltered and the filtered trajectory
//  F   finished (status kFinished, output == (x_set, 0, 0) bit for bit) within
//      T_bound = 1.5·T_sg + T_filter, T_sg = the "stop, then go straight" time
//      ‖v₀‖/a + T_opt(d + ‖v₀‖²/(2a)) (a feasible but poor strategy), T_filter the settle time
//  O   no overshoot / spiralling, for a constant set-point, from the first sample k₀ at which
//      the trajectory approaches with the velocity pointing at the set-point
//      (v̂_r > 0, |v̂_⊥| ≤ tan 10° · v̂_r) and its own braking need (Eq. 4.34 at k) is ≤ a_max
//      (before that an overshoot may be unavoidable; note that Eq. 4.26 scales both components,
//      so a need > a_max can overshoot even when v̂_r²/(2 l̂) ≤ a_max):
//      l̂[k+1] ≤ l̂[k] + a_max T²/4 (the distance to the set-point never grows, up to the
//      two-sample termination's ≤ a T²/16 = 29 nm);
//  O2  the position seen from the set-point never winds more than 240° around it (no loop;
//      passing a set-point that jumped in front of the trajectory and coming back sweeps
//      ≈ 180°–210° in the sweeps).

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>
#include <tuple>

#include "otg_test_util.hpp"

namespace dartcatch::motion {
namespace {

using testing::shipped_motion;

// O1: "the velocity points at the set-point": |v̂_⊥| ≤ tan(10°)·v̂_r.
const double kAlignedTan = std::tan(10.0 * std::numbers::pi / 180.0);
// O2: the position, seen from the set-point, never winds more than this around it.
constexpr double kMaxSwept = 240.0 * std::numbers::pi / 180.0;
double g_max_swept = 0.0;

// Sanitizer builds (Debug, ASan+UBSan) run each OTG step ~100× slower: fewer cases there, and the
// rapidcheck property only in optimised builds.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define DARTCATCH_OTG_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define DARTCATCH_OTG_SANITIZED 1
#endif
#endif
#ifdef DARTCATCH_OTG_SANITIZED
constexpr int kSweepCases = 20;
#else
constexpr int kSweepCases = 1000;
#endif

struct Scenario {
  MotionParams params;
  TrajectoryPoint start;  // filtered start state given to reset()
  Pose target;
  Pose target2;
  int switch_at;  // −1: no jump

  [[nodiscard]] std::string describe() const {
    std::ostringstream os;
    os.precision(17);
    os << "filter " << static_cast<int>(params.filter.type) << " v_max " << params.limits.v_max
       << " a_max " << params.limits.a_max << " omega_max " << params.limits.omega_max
       << " omega_dot_max " << params.limits.omega_dot_max << " j_step " << params.filter.jerk_step
       << "\n start r " << start.position.transpose() << " v " << start.velocity.transpose()
       << " a " << start.acceleration.transpose() << "\n target " << target.transpose()
       << " target2 " << target2.transpose() << " switch_at " << switch_at;
    return os.str();
  }
};

double optimal_time(double d, double v_max, double a_max) {
  if (d * a_max <= v_max * v_max) return 2.0 * std::sqrt(d / a_max);
  return d / v_max + v_max / a_max;
}

double stop_and_go_time(double v0, double d, double v_max, double a_max) {
  return v0 / a_max + optimal_time(d + v0 * v0 / (2.0 * a_max), v_max, a_max);
}

/// Jerk bound J of the filter for an input bounded by `a_max` (see the header comment).
double jerk_bound(const MotionParams& p, double a_max) {
  const double ts = p.sample_time;
  switch (p.filter.type) {
    case JerkFilterType::kNone:
      return std::numeric_limits<double>::infinity();
    case JerkFilterType::kFir:
      return 2.0 * a_max / (fir_length(p) * ts);
    case JerkFilterType::kIir: {
      // Impulse response of the acceleration channel: feed a unit impulse.
      MotionParams q = p;
      JerkFilter f;
      f.configure(make_jerk_filter_coefficients(q), TrajectoryPoint{});
      double prev = 0.0;
      double tv = 0.0;
      TrajectoryPoint in;
      TrajectoryPoint out;
      for (int k = 0; k < 200000; ++k) {
        in.acceleration.x() = k == 0 ? 1.0 : 0.0;
        f.step(in, out);
        tv += std::abs(out.acceleration.x() - prev);
        prev = out.acceleration.x();
        if (k > 10 && std::abs(prev) < 1e-18) break;
      }
      return a_max / ts * (tv + std::abs(prev));
    }
  }
  return 0.0;
}

Scenario random_scenario(std::mt19937_64& rng, bool random_limits, JerkFilterType filter) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario s;
  s.params = shipped_motion(filter);
  if (random_limits) {
    s.params.limits.v_max = 0.5 + 3.0 * u(rng);
    s.params.limits.a_max = 5.0 + 45.0 * u(rng);
    s.params.limits.omega_max = 2.0 + 15.0 * u(rng);
    s.params.limits.omega_dot_max = 20.0 + 200.0 * u(rng);
    s.params.filter.jerk_step = 1000.0 + 5000.0 * u(rng);
  }
  const auto& l = s.params.limits;
  auto disk = [&](double radius) {
    const double r = radius * std::sqrt(u(rng));
    const double t = 2.0 * std::numbers::pi * u(rng);
    return Vec2(r * std::cos(t), r * std::sin(t));
  };
  s.start.position << disk(0.25), (u(rng) - 0.5) * 1.0;
  if (u(rng) < 0.7) {  // moving start (a set-point change during a motion)
    const double speed = l.v_max * std::min(1.0, 1.1 * u(rng));
    const Vec2 v = disk(1.0).normalized() * speed;
    s.start.velocity << v, (2.0 * u(rng) - 1.0) * l.omega_max;
  }
  s.target << disk(0.3), (u(rng) - 0.5) * 1.5;
  if (u(rng) < 0.2) s.target.head<2>() = s.start.position.head<2>() + disk(1e-5);  // tiny move
  s.switch_at = u(rng) < 0.5 ? static_cast<int>(2000 * u(rng)) : -1;
  s.target2 << disk(0.3), (u(rng) - 0.5) * 1.5;
  return s;
}

struct Check {
  bool ok = true;
  std::string why;
  int samples = 0;
  void fail(const std::string& w, int k) {
    if (!ok) return;
    ok = false;
    why = w + " at sample " + std::to_string(k);
  }
};

/// Runs one scenario (unfiltered start state = filtered start for kNone) and checks L, J, C, F, O.
Check run_checks(const Scenario& sc) {
  Check c;
  const MotionParams& p = sc.params;
  const auto& lim = p.limits;
  const double ts = p.sample_time;
  TrajectoryGenerator otg(p);
  otg.reset(sc.start);
  const double tol = 1 + 1e-9;
  const double j_max = jerk_bound(p, lim.a_max);
  const double jphi_max = jerk_bound(p, lim.omega_dot_max);

  // F: bound on the time from the last set-point change.
  auto time_bound = [&](const TrajectoryPoint& from, const Pose& target) {
    const double tr =
        stop_and_go_time(from.velocity.head<2>().norm(), (target - from.position).head<2>().norm(),
                         lim.v_max, lim.a_max);
    const double rot =
        stop_and_go_time(std::abs(from.velocity(2)), std::abs(target(2) - from.position(2)),
                         lim.omega_max, lim.omega_dot_max);
    const double filter = p.filter.type == JerkFilterType::kFir   ? fir_length(p) * ts
                          : p.filter.type == JerkFilterType::kIir ? 0.12
                                                                  : 0.0;
    return 1.5 * std::max(tr, rot) + filter + 4 * ts;
  };

  TrajectoryPoint prev_out = sc.start;
  TrajectoryPoint prev_un = otg.unfiltered();
  Pose target = sc.target;
  int seg_start = 0;
  double bound = time_bound(otg.unfiltered(), target);
  // O: state of the overshoot check for the current set-point.
  bool approaching = false;
  double swept = 0.0;
  double max_swept = 0.0;
  Vec2 prev_rel = Vec2::Zero();
  double prev_l = 0.0;
  bool finished = false;
  const int max_steps = 40000;
  for (int k = 0; k < max_steps && c.ok; ++k) {
    if (k == sc.switch_at && sc.switch_at >= 0 && !finished) {
      target = sc.target2;
      seg_start = k;
      bound = time_bound(otg.unfiltered(), target);
      approaching = false;
    }
    TrajectoryPoint out;
    const OtgStatus st = otg.step(target, out);
    TrajectoryPoint un = otg.unfiltered();
    c.samples = k;
    // L1, L2
    for (const TrajectoryPoint* x : {&un, &out}) {
      if (x->velocity.head<2>().norm() > lim.v_max * tol) c.fail("‖v‖ > v_max", k);
      if (x->acceleration.head<2>().norm() > lim.a_max * tol) c.fail("‖a‖ > a_max", k);
      if (std::abs(x->velocity(2)) > lim.omega_max * tol) c.fail("|ω| > ω_max", k);
      if (std::abs(x->acceleration(2)) > lim.omega_dot_max * tol) c.fail("|ω̇| > ω̇_max", k);
    }
    // J
    const double jerk = (out.acceleration - prev_out.acceleration).head<2>().norm() / ts;
    if (jerk > j_max * tol) c.fail("jerk " + std::to_string(jerk) + " > bound", k);
    const double jphi = std::abs(out.acceleration(2) - prev_out.acceleration(2)) / ts;
    if (jphi > jphi_max * tol) c.fail("angular jerk above bound", k);
    // C
    for (const auto& [now, before, name] :
         {std::tuple{&out, &prev_out, "filtered"}, std::tuple{&un, &prev_un, "unfiltered"}}) {
      const Pose r_pred =
          before->position + before->velocity * ts + 0.5 * before->acceleration * ts * ts;
      const Pose v_pred = before->velocity + before->acceleration * ts;
      if ((now->position - r_pred).cwiseAbs().maxCoeff() > 1e-9) {
        c.fail(std::string(name) + " position not continuous: " +
                   std::to_string((now->position - r_pred).cwiseAbs().maxCoeff()),
               k);
      }
      if ((now->velocity - v_pred).cwiseAbs().maxCoeff() > 1e-9) {
        c.fail(std::string(name) + " velocity not continuous", k);
      }
    }
    // O (translation, unfiltered, constant set-point)
    const Vec2 rel = un.position.head<2>() - target.head<2>();
    const double l = rel.norm();
    if (k == seg_start) {
      swept = 0.0;
      max_swept = 0.0;
      prev_rel = rel;
    } else if (l > 1e-6 && prev_rel.norm() > 1e-6) {  // O2: winding around the set-point
      swept += std::atan2(prev_rel.x() * rel.y() - prev_rel.y() * rel.x(), prev_rel.dot(rel));
      max_swept = std::max(max_swept, std::abs(swept));
      g_max_swept = std::max(g_max_swept, max_swept);
      if (max_swept > kMaxSwept) c.fail("spirals around the set-point", k);
    }
    prev_rel = rel;
    if (!approaching && k > seg_start && l > 0.0) {  // O1: monotone final approach
      const double v_r = -un.velocity.head<2>().dot(rel) / l;
      const double v_perp = std::abs(un.velocity.x() * rel.y() - un.velocity.y() * rel.x()) / l;
      const double speed = un.velocity.head<2>().norm();
      // The algorithm's own braking need, Eq. 4.34 with α of Eq. 4.27.
      const double alpha = v_r > 0.0 ? std::min(speed / (6.0 * v_r), 1.0) : 1.0;
      const double need =
          v_r / (2.0 * l) * std::sqrt(v_perp * v_perp / (alpha * alpha) + v_r * v_r);
      if (v_r > 0.0 && v_perp <= kAlignedTan * v_r && need <= lim.a_max) {
        approaching = true;
        prev_l = l;
      }
    } else if (approaching) {
      if (l > prev_l + lim.a_max * ts * ts / 4.0) {
        c.fail("distance to the set-point grows: " + std::to_string(l - prev_l), k);
      }
      prev_l = l;
    }
    prev_out = out;
    prev_un = un;
    if (st == OtgStatus::kFinished && !finished) {
      finished = true;
      if (!(out.position == target) || !out.velocity.isZero(0.0) || !out.acceleration.isZero(0.0)) {
        c.fail("finished but not exactly at rest on the set-point", k);
      }
      if ((k - seg_start) * ts > bound) {
        c.fail(
            "took " + std::to_string((k - seg_start) * ts) + " s > bound " + std::to_string(bound),
            k);
      }
      if (sc.switch_at < 0 || k >= sc.switch_at) break;
    }
    if (st == OtgStatus::kInvalidTarget) c.fail("kInvalidTarget for a finite target", k);
  }
  if (c.ok && !finished) c.fail("not finished", max_steps);
  return c;
}

void sweep(JerkFilterType filter, bool random_limits, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  g_max_swept = 0;
  int failures = 0;
  for (int i = 0; i < kSweepCases && failures < 3; ++i) {
    const Scenario sc = random_scenario(rng, random_limits, filter);
    const Check c = run_checks(sc);
    if (!c.ok) {
      ++failures;
      ADD_FAILURE() << "seed " << seed << " case " << i << ": " << c.why << "\n" << sc.describe();
    }
  }
  std::printf("largest winding around a set-point: %.1f°\n", g_max_swept * 180 / std::numbers::pi);
}

TEST(OtgProperty, UnfilteredSweepShippedLimits) { sweep(JerkFilterType::kNone, false, 1); }
TEST(OtgProperty, UnfilteredSweepRandomLimits) { sweep(JerkFilterType::kNone, true, 2); }
TEST(OtgProperty, FirSweepShippedLimits) { sweep(JerkFilterType::kFir, false, 3); }
TEST(OtgProperty, FirSweepRandomLimits) { sweep(JerkFilterType::kFir, true, 4); }
TEST(OtgProperty, IirSweepShippedLimits) { sweep(JerkFilterType::kIir, false, 5); }

TEST(OtgProperty, JerkBoundsOfTheShippedFilters) {
  // FIR: 2 a_max / (N T_s) = 6000 m/s³ worst case; a step from rest gives j_step = 3000 m/s³.
  EXPECT_NEAR(jerk_bound(shipped_motion(JerkFilterType::kFir), 30.0), 6000.0, 1e-9);
  // IIR n = 3, p = −400/s: the impulse response peaks at t = 2/λ with h = 2λe⁻² = 108.3/s, so a
  // step of a_max gives ≈ 30·108.3 = 3248 m/s³ (the thesis: "similar" to the FIR's), a reversal
  // twice that.
  EXPECT_NEAR(jerk_bound(shipped_motion(JerkFilterType::kIir), 30.0),
              2 * 30 * 2 * 400 * std::exp(-2.0), 60.0);
}

#ifndef DARTCATCH_OTG_SANITIZED
// rapidcheck: the same checks, shrinking to a minimal failing scenario.
RC_GTEST_PROP(OtgRapidcheck, LimitsContinuityAndTermination, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(0, 1u << 30);
  const auto filter =
      *rc::gen::element(JerkFilterType::kNone, JerkFilterType::kFir, JerkFilterType::kIir);
  std::mt19937_64 rng(seed);
  const Scenario sc = random_scenario(rng, true, filter);
  const Check c = run_checks(sc);
  RC_ASSERT_FALSE(!c.ok && (RC_LOG() << c.why << "\n" << sc.describe() << "\n", true));
}

#endif

}  // namespace
}  // namespace dartcatch::motion
