// The OTG against the time-optimal solution of Eq. 4.39 (IPOPT, engine/reference/otg_reference):
// the scenario of Fig. 4.4/4.5 (Eq. 4.40/4.41: r₀ = 0, r_set = [1, 0] m, ‖v₀‖ = 1 m/s at angle
// α₀, v_max = 1 m/s, a_max = 1 m/s², f_s = 8 kHz, no jerk filter).

#include "reference/otg_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace dartcatch::reference {
namespace {

constexpr double kTs = 1.0 / 8000.0;

TEST(OtgReference, StraightMovesMatchTheAnalyticOptimum) {
  // Rest to rest, 0.1 m at 30 m/s² (Eq. 5.1): T* = 2·sqrt(0.1/30) = 115.47 ms.
  TimeOptimalProblem p;
  p.r_set = Vec2(0.1, 0.0);
  p.v_max = 2.5;
  p.a_max = 30.0;
  p.intervals = 200;
  const TimeOptimalSolution s = solve_time_optimal(p);
  ASSERT_TRUE(s.solved) << "ipopt status " << s.ipopt_status;
  // With an even N the switch falls on a node: the ZOH transcription is exact.
  EXPECT_NEAR(s.duration, 2.0 * std::sqrt(0.1 / 30.0), 1e-7);
  // Eq. 4.44, 0.3 m reaching v_max: 0.3/2.5 + 2.5/30 = 203.33 ms; the switches fall between
  // nodes, so T_N ≥ T* (N = 100: +0.8 µs). (Started from the OTG's own trajectory, where the
  // velocity bound is active at hundreds of nodes, IPOPT needs ≈200 iterations: the smooth
  // built-in guess is far cheaper here.)
  p.r_set = Vec2(0.3, 0.0);
  p.intervals = 100;
  const TimeOptimalSolution s2 = solve_time_optimal(p);
  ASSERT_TRUE(s2.solved) << "ipopt status " << s2.ipopt_status;
  EXPECT_GE(s2.duration, 0.3 / 2.5 + 2.5 / 30.0 - 1e-9);
  EXPECT_NEAR(s2.duration, 0.3 / 2.5 + 2.5 / 30.0, 1e-5);
}

TEST(OtgReference, ExcessTimeOfFig45) {
  // α₀ = 0°: coast 0.5 s then brake 1 s → T* = 1.5 s; α₀ = 180°: brake 1 s (0.5 m away), then
  // 1.5 m from rest with v_max: 1.5 + 1 → T* = 3.5 s. Both straight: the OTG is optimal (O3).
  for (const double deg : {0.0, 45.0, 90.0, 120.0, 180.0}) {
    const ExcessTimeCase c = compare_with_optimum(deg * std::numbers::pi / 180.0, 1.0,
                                                  Vec2(1.0, 0.0), 1.0, 1.0, kTs, 300);
    ASSERT_TRUE(c.solved) << "α0 " << deg;
    // The OTG can never beat the optimum (beyond the transcription's own error, ≤ 1 sample).
    EXPECT_GE(c.t_otg, c.t_opt - kTs)
        << "α0 " << deg << " t_otg " << c.t_otg << " t_opt " << c.t_opt;
    EXPECT_LE(c.otg_max_speed, 1.0 + 1e-9);
    if (deg == 0.0) EXPECT_NEAR(c.t_opt, 1.5, 1e-3);
    if (deg == 180.0) EXPECT_NEAR(c.t_opt, 3.5, 1e-3);
    if (deg == 0.0 || deg == 180.0) {
      EXPECT_LE(c.t_otg - c.t_opt, 3 * kTs) << "straight motion not time-optimal, α0 " << deg;
    }
    // The thesis reports 3–5 % for the curved cases (Fig. 4.5); we assert below 6 %.
    EXPECT_LT(c.excess, 0.06) << "α0 " << deg << " t_otg " << c.t_otg << " t_opt " << c.t_opt;
    std::printf("alpha0 %5.1f deg  t_otg %.4f s  t_opt %.4f s  excess %6.2f %%\n", deg, c.t_otg,
                c.t_opt, 100.0 * c.excess);
  }
}

}  // namespace
}  // namespace dartcatch::reference
