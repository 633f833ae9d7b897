// Straight motions of the OTG (thesis Sect. 4.3, objective O3): time-optimal (bang-bang or
// bang-coast-bang) within one sample, with and without the jerk filters; the rotation as the
// 1D special case (Sect. 4.3.2); FIR length of Eq. 4.36.

#include <gtest/gtest.h>

#include <cmath>

#include "otg_test_util.hpp"

namespace dartcatch::motion {
namespace {

using testing::finish_index;
using testing::run;
using testing::shipped_motion;
using testing::unfiltered_finish_index;

/// Time-optimal rest-to-rest time of a straight move of length d [m] (bang-bang if the peak
/// speed √(d a) stays below v_max, else bang-coast-bang).
double optimal_time(double d, double v_max, double a_max) {
  if (d * a_max <= v_max * v_max) return 2.0 * std::sqrt(d / a_max);
  return d / v_max + v_max / a_max;
}

TEST(OtgStraight, FirLengthIs80ForTableA3) {  // Eq. 4.36, ERRATA: 80 samples (10 ms)
  const MotionParams p = shipped_motion(JerkFilterType::kFir);
  EXPECT_DOUBLE_EQ(p.sample_time, 1.0 / 8000.0);
  EXPECT_EQ(fir_length(p), 80);
  EXPECT_EQ(compute_fir_length(30.0, 3000.0, 1.0 / 8000.0), 80);  // not 81 from rounding
  EXPECT_EQ(compute_fir_length(30.0, 2999.0, 1.0 / 8000.0), 81);  // ceiling of 80.03
  EXPECT_EQ(compute_fir_length(1.0, 1e7, 1.0 / 8000.0), 1);
}

TEST(OtgStraight, ThesisNumbersOfTheStraightMoves) {
  // Eq. 5.1: 0.1 m, acceleration-dominated: 2·sqrt(0.1/30) = 115.5 ms (the thesis measures
  // "approximately 110 ms" on the robot, Sect. 7.2). Eq. 4.44: 0.3 m reaches v_max = 2.5 m/s:
  // 0.3/2.5 + 2.5/30 = 203.3 ms.
  EXPECT_NEAR(optimal_time(0.1, 2.5, 30.0), 0.11547, 1e-5);
  EXPECT_NEAR(optimal_time(0.3, 2.5, 30.0), 0.20333, 1e-5);
}

struct StraightCase {
  Pose target;
  JerkFilterType filter;
};

class OtgStraightMove : public ::testing::TestWithParam<StraightCase> {};

TEST_P(OtgStraightMove, FromRestIsTimeOptimalWithinOneSample) {
  const StraightCase c = GetParam();
  const MotionParams p = shipped_motion(c.filter);
  const double ts = p.sample_time;
  TrajectoryGenerator otg(p);
  const auto s = run(otg, c.target, 20000);
  const int end = finish_index(s);
  ASSERT_GE(end, 0) << "did not finish";
  const double d = c.target.head<2>().norm();
  const double phi = std::abs(c.target(2));
  const double t_opt = std::max(optimal_time(d, p.limits.v_max, p.limits.a_max),
                                optimal_time(phi, p.limits.omega_max, p.limits.omega_dot_max));
  // Sample k (the k-th step after reset at t = 0) is the state at t = k T_s.
  const double t_unfiltered = unfiltered_finish_index(s) * ts;
  EXPECT_GE(t_unfiltered, t_opt - ts) << "faster than the optimum: limits violated?";
  // The samples can only stop on the grid: the bound is the analytic time rounded up to the
  // grid plus one sample (e.g. 0.1 m: 923.76 samples → at most 925; we take 925).
  EXPECT_LE(t_unfiltered, (std::ceil(t_opt / ts - 1e-9) + 1.0) * ts + 1e-12)
      << "target " << c.target.transpose() << " t_opt " << t_opt;
  const double t_end = end * ts;
  if (c.filter == JerkFilterType::kFir) {
    // The moving average settles exactly N − 1 samples after its input: + 10 ms (Sect. 4.4.4).
    EXPECT_NEAR(t_end - t_unfiltered, (fir_length(p) - 1) * ts, 0.5 * ts);
  } else if (c.filter == JerkFilterType::kNone) {
    EXPECT_NEAR(t_end, t_unfiltered, 0.5 * ts);
  } else {
    // The IIR (n = 3, p = −400/s) has a ≈20 ms rise time (Sect. 4.4.4) but reaches the 1e-12
    // snap tolerance only after ≈95 ms: (λt)²/2·e^{−λt}·30 m/s² < 1e-12 for λt ≳ 38.
    EXPECT_LE(t_end - t_unfiltered, 0.110);
  }
  // Ends exactly on the set-point at rest.
  EXPECT_EQ(s.back().out.position, c.target);
  EXPECT_TRUE(s.back().out.velocity.isZero(0.0));
  EXPECT_TRUE(s.back().out.acceleration.isZero(0.0));
}

INSTANTIATE_TEST_SUITE_P(
    Moves, OtgStraightMove,
    ::testing::Values(StraightCase{Pose(0.1, 0.0, 0.0), JerkFilterType::kNone},  // Eq. 5.1
                      StraightCase{Pose(0.1, 0.0, 0.0), JerkFilterType::kFir},
                      StraightCase{Pose(0.1, 0.0, 0.0), JerkFilterType::kIir},
                      StraightCase{Pose(0.3, 0.0, 0.0), JerkFilterType::kNone},  // Eq. 4.44
                      StraightCase{Pose(0.3, 0.0, 0.0), JerkFilterType::kFir},
                      StraightCase{Pose(0.3, 0.0, 0.0), JerkFilterType::kIir},
                      StraightCase{Pose(-0.12, 0.21, 0.0), JerkFilterType::kNone},  // oblique
                      StraightCase{Pose(0.0, 0.0, 0.5), JerkFilterType::kNone},     // rotation
                      StraightCase{Pose(0.0, 0.0, -3.0), JerkFilterType::kNone},    // ω_max hit
                      StraightCase{Pose(0.0, 0.0, 1e-7), JerkFilterType::kNone},    // tiny
                      StraightCase{Pose(3e-6, 0.0, 0.0), JerkFilterType::kFir}));

TEST(OtgStraight, BangCoastBangProfileOfThe03mMove) {
  // Eq. 4.44 unfiltered: â ∈ {a_max, 0, −a_max} along x (Sect. 4.4.4: "switches between the
  // limit a_max, zero, and −a_max"), ‖v̂‖ ≤ v_max, coasting at exactly v_max.
  const MotionParams p = shipped_motion(JerkFilterType::kNone);
  TrajectoryGenerator otg(p);
  const auto s = run(otg, Pose(0.3, 0.0, 0.0), 5000);
  int coast = 0;
  for (const auto& x : s) {
    const double a = x.unfiltered.acceleration.x();
    EXPECT_EQ(x.unfiltered.position.y(), 0.0);
    EXPECT_LE(x.unfiltered.velocity.norm(), p.limits.v_max * (1.0 + 1e-12));
    if (std::abs(x.unfiltered.velocity.x() - p.limits.v_max) < 1e-9 && std::abs(a) < 1e-9) {
      ++coast;
    }
  }
  // Coasting lasts 0.3/2.5 − 2.5/30 = 36.7 ms ≈ 293 samples.
  EXPECT_NEAR(coast, 293, 3);
}

}  // namespace
}  // namespace dartcatch::motion
