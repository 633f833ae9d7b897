// Jerk filters of Sect. 4.3.3: FIR moving average (Eq. 4.36/4.37) and the n-th order IIR of
// Eq. 4.38 discretised exactly (ZOH). DC gain 1, non-negative impulse responses, the FIR's
// trapezoid, the IIR's match with the continuous step response, consistent reset.

#include "motion/jerk_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "otg_test_util.hpp"

namespace dartcatch::motion {
namespace {

using testing::shipped_motion;

JerkFilter make(JerkFilterType type, MotionParams p = shipped_motion()) {
  p.filter.type = type;
  JerkFilter f;
  f.configure(make_jerk_filter_coefficients(p), TrajectoryPoint{});
  return f;
}

TEST(JerkFilter, FirStepIsTheTrapezoidOfSect444) {
  // A step of â from 0 to a_max: the output ramps linearly over N = 80 samples (10 ms) with the
  // jerk j_step = a_max / (N T_s) = 3000 m/s³, then holds a_max exactly.
  JerkFilter f = make(JerkFilterType::kFir);
  const double ts = shipped_motion().sample_time;
  TrajectoryPoint in;
  TrajectoryPoint out;
  in.acceleration.x() = 30.0;
  double prev = 0.0;
  for (int k = 0; k < 100; ++k) {
    f.step(in, out);
    const double expected = k < 80 ? 30.0 * (k + 1) / 80.0 : 30.0;
    ASSERT_NEAR(out.acceleration.x(), expected, 1e-12) << "k " << k;
    if (k < 80) EXPECT_NEAR((out.acceleration.x() - prev) / ts, 3000.0, 1e-6) << "k " << k;
    prev = out.acceleration.x();
  }
  EXPECT_EQ(out.acceleration.x(), 30.0);  // settled: exact
  EXPECT_TRUE(f.settled());
}

TEST(JerkFilter, IirMatchesTheContinuousStepResponseAtTheSamples) {
  // G(s) = λ³/(s+λ)³, λ = 400/s (Eq. 4.45). Step response y(t) = 1 − e^{−λt}(1 + λt + (λt)²/2).
  // Our output at sample k is the continuous response at the end of the k-th hold interval,
  // t = (k+1) T_s, because the ZOH input u[k] is applied over [k T_s, (k+1) T_s).
  JerkFilter f = make(JerkFilterType::kIir);
  const double ts = shipped_motion().sample_time;
  TrajectoryPoint in;
  TrajectoryPoint out;
  in.acceleration.y() = 1.0;
  double worst = 0.0;
  double peak_jerk = 0.0;
  double prev = 0.0;
  for (int k = 0; k < 2000; ++k) {
    f.step(in, out);
    const double x = 400.0 * (k + 1) * ts;
    const double y = 1.0 - std::exp(-x) * (1.0 + x + 0.5 * x * x);
    worst = std::max(worst, std::abs(out.acceleration.y() - y));
    peak_jerk = std::max(peak_jerk, (out.acceleration.y() - prev) / ts);
    prev = out.acceleration.y();
  }
  EXPECT_LT(worst, 1e-12);
  // DC gain 1 (exact after settling) and the 10–90 % rise time the thesis quotes as ≈20 ms.
  EXPECT_EQ(out.acceleration.y(), 1.0);
  double t10 = 0.0;
  double t90 = 0.0;
  for (double t = 0.0; t < 0.1; t += 1e-6) {
    const double x = 400.0 * t;
    const double y = 1.0 - std::exp(-x) * (1.0 + x + 0.5 * x * x);
    if (t10 == 0.0 && y >= 0.1) t10 = t;
    if (t90 == 0.0 && y >= 0.9) t90 = t;
  }
  EXPECT_NEAR(t90 - t10, 0.0106, 0.0005);  // 10–90 %: 10.6 ms; 0–100 % "≈20 ms" (Fig. 4.8)
  EXPECT_NEAR(t90, 0.0133, 0.0005);
  // Peak jerk for a step of a_max = 30: 30 · 2λe⁻² = 3248 m/s³ ("similar" to the FIR's 3000).
  EXPECT_NEAR(30.0 * peak_jerk, 3248.0, 10.0);
}

TEST(JerkFilter, ImpulseResponsesAreNonNegativeWithUnitSum) {
  for (const JerkFilterType type : {JerkFilterType::kFir, JerkFilterType::kIir}) {
    for (const int order : {1, 2, 3, 5, 8}) {
      MotionParams p = shipped_motion();
      p.filter.iir_order = order;
      JerkFilter f = make(type, p);
      TrajectoryPoint in;
      TrajectoryPoint out;
      double sum = 0.0;
      for (int k = 0; k < 4000; ++k) {  // 4000 T_s = 0.5 s: the IIR tail is < 1e-12 by then
        in.velocity.z() = k == 0 ? 1.0 : 0.0;
        f.step(in, out);
        ASSERT_GE(out.velocity.z(), 0.0) << "type " << static_cast<int>(type) << " k " << k;
        sum += out.velocity.z();
      }
      // The IIR tail is cut when every state is below kIirSettleTolerance = 1e-12: the
      // missing tail is ≈ 1e-12 / (1 − e^{−λT}) ≈ 2e-11.
      EXPECT_NEAR(sum, 1.0, 1e-10) << "type " << static_cast<int>(type) << " order " << order;
    }
  }
}

TEST(JerkFilter, ResetToAMovingOutputIsConsistent) {
  // After reset_to_output(x) the memory is a constant-acceleration past: the filter output is
  // exactly x, and feeding the continuation of that past gives the continuation of x.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double ts = shipped_motion().sample_time;
  for (const JerkFilterType type :
       {JerkFilterType::kNone, JerkFilterType::kFir, JerkFilterType::kIir}) {
    for (int trial = 0; trial < 50; ++trial) {
      JerkFilter f = make(type);
      TrajectoryPoint x;
      x.position = Pose(u(rng), u(rng), u(rng)) * 0.3;
      x.velocity = Pose(u(rng), u(rng), u(rng)) * 2.0;
      x.acceleration = Pose(u(rng), u(rng), u(rng)) * 30.0;
      TrajectoryPoint in = f.reset_to_output(x, ts);
      for (int k = 1; k <= 200; ++k) {
        in.position += in.velocity * ts + 0.5 * in.acceleration * ts * ts;
        in.velocity += in.acceleration * ts;
        TrajectoryPoint out;
        f.step(in, out);
        const double t = k * ts;
        const Pose r = x.position + x.velocity * t + 0.5 * x.acceleration * t * t;
        ASSERT_LT((out.position - r).cwiseAbs().maxCoeff(), 1e-10)
            << "type " << static_cast<int>(type) << " trial " << trial << " k " << k;
        ASSERT_LT((out.velocity - (x.velocity + x.acceleration * t)).cwiseAbs().maxCoeff(), 1e-9);
        ASSERT_LT((out.acceleration - x.acceleration).cwiseAbs().maxCoeff(), 1e-9);
      }
    }
  }
}

TEST(JerkFilter, CoefficientsRejectBadParameters) {
  MotionParams p = shipped_motion(JerkFilterType::kFir);
  p.filter.jerk_step = 10.0;  // N = 30 / (10 · 125 µs) = 24000 > 2048
  EXPECT_THROW((void)make_jerk_filter_coefficients(p), std::invalid_argument);
  p = shipped_motion(JerkFilterType::kIir);
  p.filter.iir_pole = 400.0;  // unstable
  EXPECT_THROW((void)make_jerk_filter_coefficients(p), std::invalid_argument);
  p.filter.iir_pole = -400.0;
  p.filter.iir_order = 9;
  EXPECT_THROW((void)make_jerk_filter_coefficients(p), std::invalid_argument);
}

}  // namespace
}  // namespace dartcatch::motion
