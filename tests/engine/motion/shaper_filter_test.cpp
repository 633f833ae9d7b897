// InputShaper (the real-time filter): step response, exact DC gain, equality with the direct
// convolution / Eq. 5.2 difference equation, p/v/a consistency, live parameters, no allocation.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "motion/input_shaper.hpp"
#include "motion/shaper_oscillator.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::motion {
namespace {

constexpr double kTs = 1.0 / 8000.0;
constexpr ShaperType kAll[] = {ShaperType::kNone, ShaperType::kNotch, ShaperType::kZv,
                               ShaperType::kZvd,  ShaperType::kEi,    ShaperType::kRobust};

ShaperParams params(ShaperType type) {
  ShaperParams p = test::shipped_config().shaper;
  p.type = type;
  return p;
}

/// One designed shaper per type (index = enum value), copied by tests that need many: keeps
/// the EI bisection and robust scan out of the loops (they dominate under ASan).
const InputShaper& prototype(ShaperType t) {
  static const std::vector<InputShaper> all = [] {
    std::vector<InputShaper> v;
    for (ShaperType type : kAll) v.emplace_back(params(type));
    return v;
  }();
  return all[static_cast<std::size_t>(t)];
}

TrajectoryPoint point(double p, double v, double a) {
  TrajectoryPoint t;
  t.position = Pose(p, -0.5 * p, 2.0 * p);
  t.velocity = Pose(v, -0.5 * v, 2.0 * v);
  t.acceleration = Pose(a, -0.5 * a, 2.0 * a);
  return t;
}

TEST(InputShaper, ZvStepResponseIsTwoSteps) {
  InputShaper s(params(ShaperType::kZv));
  const double k = s.design().k;
  ASSERT_EQ(s.delay(), 667);
  for (int i = 0; i < 2000; ++i) {
    const TrajectoryPoint& y = s.step(point(1.0, 0.0, 0.0));
    const double expected = i < 667 ? 1.0 / (1.0 + k) : 1.0;  // Eq. 5.6
    ASSERT_NEAR(y.position.x(), expected, 1e-15) << "sample " << i;
    if (i >= 667) ASSERT_EQ(y.position.x(), 1.0) << "exact after the last impulse";
  }
  EXPECT_TRUE(s.at_rest());
}

TEST(InputShaper, ConstantInputIsReproducedExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (ShaperType t : kAll) {
    InputShaper s(params(t));
    const TrajectoryPoint c = point(u(rng), 0.0, 0.0);
    s.reset(c);
    for (int i = 0; i < 3000; ++i) {
      const TrajectoryPoint& y = s.step(c);
      ASSERT_EQ(y.position, c.position) << to_string(t) << " sample " << i;
      ASSERT_EQ(y.velocity, c.velocity);
    }
    EXPECT_TRUE(s.at_rest()) << to_string(t);
  }
}

TEST(InputShaper, FirEqualsDirectConvolution) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (ShaperType t : {ShaperType::kZv, ShaperType::kZvd, ShaperType::kEi, ShaperType::kRobust}) {
    InputShaper s(params(t));
    const std::vector<Impulse>& imp = s.design().impulses;
    std::vector<double> x(5000);
    for (double& v : x) v = n(rng);
    for (int k = 0; k < 5000; ++k) {
      const double y = s.step(point(x[static_cast<std::size_t>(k)], 0, 0)).position.x();
      double ref = 0.0;
      for (const Impulse& i : imp) {
        if (k - i.delay >= 0) ref += i.amplitude * x[static_cast<std::size_t>(k - i.delay)];
      }
      ASSERT_NEAR(y, ref, 1e-12) << to_string(t) << " sample " << k;
    }
  }
}

TEST(InputShaper, NotchEqualsEq52DifferenceEquation) {
  InputShaper s(params(ShaperType::kNotch));
  const double b = s.design().notch.beta;
  const double c = s.design().notch.cos_omega;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = n(rng);
    // Eq. 5.2: y = β(x − 2c x1 + x2) + 2βc y1 − (2β − 1) y2.
    const double y = b * (x - 2 * c * x1 + x2) + 2 * b * c * y1 - (2 * b - 1) * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    ASSERT_NEAR(s.step(point(x, 0, 0)).position.x(), y, 1e-9) << "sample " << k;
  }
}

TEST(InputShaper, NotchAttenuatesMinus3dBAtBandEdges) {
  // A sinusoid at the −3 dB point 2.81 Hz keeps 1/√2 of its amplitude in steady state.
  InputShaper s(params(ShaperType::kNotch));
  const double f = 2.8102;
  double peak = 0.0;
  for (int k = 0; k < 8000 * 12; ++k) {
    const double y = s.step(point(std::sin(2 * std::numbers::pi * f * k * kTs), 0, 0)).position.x();
    if (k > 8000 * 6) peak = std::max(peak, std::abs(y));
  }
  EXPECT_NEAR(peak, std::sqrt(0.5), 2e-3);
}

/// ℓ1 norm Σ|h| of the impulse response: Σ|A_i| for the FIR shapers, simulated for the notch
/// (truncated after 4 s; its poles have radius 0.996).
double l1_gain(ShaperType t) {
  if (t != ShaperType::kNotch) {
    double sum = 0.0;
    for (const Impulse& i : prototype(t).design().impulses) sum += std::abs(i.amplitude);
    return sum;
  }
  static const double notch = [] {
    InputShaper h(params(ShaperType::kNotch));
    double l1 = 0.0;
    for (int k = 0; k < 32000; ++k) {
      TrajectoryPoint in;
      in.position.x() = k == 0 ? 1.0 : 0.0;
      l1 += std::abs(h.step(in).position.x());
    }
    return l1;
  }();
  return notch;
}

RC_GTEST_PROP(InputShaper, ShapedVelocityIsDerivativeOfShapedPosition, ()) {
  // Input: sum of sinusoids with analytic v and a. Claim: the central difference of the shaped
  // position matches the shaped velocity as well as it does for the input, scaled by the
  // filter's ℓ1 gain Σ|h| (= 1 for the positive FIR shapers), plus 1e-12.
  const ShaperType t =
      *rc::gen::elementOf(std::vector<ShaperType>(std::begin(kAll), std::end(kAll)));
  const double f1 = *rc::gen::inRange(5, 300) / 10.0;
  const double f2 = *rc::gen::inRange(5, 300) / 10.0;
  const double a1 = *rc::gen::inRange(1, 100) / 1000.0;
  const double a2 = *rc::gen::inRange(1, 100) / 1000.0;
  RC_LOG() << to_string(t) << " f " << f1 << " " << f2 << " A " << a1 << " " << a2;
  InputShaper s = prototype(t);
  const double l1 = l1_gain(t);
  auto input = [&](int k) {
    const double tt = k * kTs, w1 = 2 * std::numbers::pi * f1, w2 = 2 * std::numbers::pi * f2;
    TrajectoryPoint p;
    p.position.x() = a1 * std::sin(w1 * tt) + a2 * std::cos(w2 * tt);
    p.velocity.x() = a1 * w1 * std::cos(w1 * tt) - a2 * w2 * std::sin(w2 * tt);
    p.acceleration.x() = -a1 * w1 * w1 * std::sin(w1 * tt) - a2 * w2 * w2 * std::cos(w2 * tt);
    p.position.z() = p.position.x();
    p.velocity.z() = p.velocity.x();
    p.acceleration.z() = p.acceleration.x();
    return p;
  };
  s.reset(input(0));  // not at rest, but a consistent start: errors come only from the start
  const int n = t == ShaperType::kNotch ? 8000 : s.delay() + 1500;
  std::vector<TrajectoryPoint> in(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    in[static_cast<std::size_t>(k)] = input(k);
    out[static_cast<std::size_t>(k)] = s.step(in[static_cast<std::size_t>(k)]);
  }
  // Skip the start-up transient (the delay line holds a constant, inconsistent past).
  const int skip = t == ShaperType::kNotch ? 4000 : s.delay() + 1;
  double in_err_v = 0.0, in_err_a = 0.0, out_err_v = 0.0, out_err_a = 0.0;
  for (int k = 1; k + 1 < n; ++k) {
    const auto& i0 = in[static_cast<std::size_t>(k)];
    const auto& im = in[static_cast<std::size_t>(k - 1)];
    const auto& ip = in[static_cast<std::size_t>(k + 1)];
    in_err_v = std::max(
        in_err_v, std::abs((ip.position.x() - im.position.x()) / (2 * kTs) - i0.velocity.x()));
    in_err_a = std::max(
        in_err_a, std::abs((ip.velocity.x() - im.velocity.x()) / (2 * kTs) - i0.acceleration.x()));
    if (k < skip) continue;
    const auto& o0 = out[static_cast<std::size_t>(k)];
    const auto& om = out[static_cast<std::size_t>(k - 1)];
    const auto& op = out[static_cast<std::size_t>(k + 1)];
    out_err_v = std::max(
        out_err_v, std::abs((op.position.x() - om.position.x()) / (2 * kTs) - o0.velocity.x()));
    out_err_a = std::max(
        out_err_a, std::abs((op.velocity.x() - om.velocity.x()) / (2 * kTs) - o0.acceleration.x()));
    RC_ASSERT(o0.position.z() == o0.position.x());  // all channels see the same filter
  }
  const double slack = t == ShaperType::kNotch ? 1e-6 : 1e-12;  // notch: transient tail < 1e-6
  RC_LOG() << "l1 " << l1 << " in " << in_err_v << " out " << out_err_v;
  RC_ASSERT(out_err_v <= l1 * in_err_v + slack);
  RC_ASSERT(out_err_a <= l1 * in_err_a + 1e3 * slack);
}

TEST(InputShaper, ShapedMoveIsConsistentAndKeepsLimits) {
  // The 0.1 m move of Eq. 5.1: positive shapers keep |v| ≤ v_max, |a| ≤ a_max, and the shaped
  // v and a are the derivatives of the shaped p to the input's own finite-difference accuracy.
  const auto move = straight_move(0.1, 2.5, 30.0, 80, kTs, 0.6);
  for (ShaperType t : {ShaperType::kZv, ShaperType::kZvd, ShaperType::kEi, ShaperType::kRobust}) {
    InputShaper s(params(t));
    std::vector<TrajectoryPoint> out;
    for (const auto& p : move) out.push_back(s.step(p));
    double max_v = 0, max_a = 0, err = 0, in_err = 0;
    for (std::size_t k = 1; k + 1 < out.size(); ++k) {
      max_v = std::max(max_v, std::abs(out[k].velocity.x()));
      max_a = std::max(max_a, std::abs(out[k].acceleration.x()));
      err = std::max(err, std::abs((out[k + 1].position.x() - out[k - 1].position.x()) / (2 * kTs) -
                                   out[k].velocity.x()));
      in_err = std::max(in_err,
                        std::abs((move[k + 1].position.x() - move[k - 1].position.x()) / (2 * kTs) -
                                 move[k].velocity.x()));
    }
    EXPECT_LE(max_v, 2.5) << to_string(t);
    EXPECT_LE(max_a, 30.0 + 1e-9) << to_string(t);
    EXPECT_LE(err, in_err + 1e-12) << to_string(t) << " input FD error " << in_err;
    EXPECT_LT(in_err, 1e-3);  // [m/s]: v sampled exactly, p piecewise quadratic
    EXPECT_EQ(out.back().position.x(), move.back().position.x()) << to_string(t);
  }
}

TEST(InputShaper, InvalidLiveParametersAreRejectedAndNothingChanges) {
  InputShaper s(params(ShaperType::kZv));
  ShaperParams bad = params(ShaperType::kNotch);
  bad.notch_bandwidth = -1.0;
  std::string error;
  EXPECT_FALSE(s.request_params(bad, &error));
  EXPECT_NE(error.find("notch_bandwidth"), std::string::npos) << error;
  EXPECT_FALSE(s.has_pending_params());
  bad = params(ShaperType::kZv);
  bad.sample_time = 1.0 / 4000.0;
  EXPECT_FALSE(s.request_params(bad, &error));
  EXPECT_NE(error.find("sample_time"), std::string::npos) << error;
  for (int i = 0; i < 2000; ++i) (void)s.step(point(0.05, 0, 0));
  EXPECT_EQ(s.params().type, ShaperType::kZv);
}

TEST(InputShaper, LiveParametersApplyOnlyAtRestWithoutJump) {
  const auto move = straight_move(0.1, 2.5, 30.0, 80, kTs, 0.0);
  for (ShaperType from : kAll) {
    for (ShaperType to : kAll) {
      InputShaper s = prototype(from);
      s.reset(TrajectoryPoint{});
      // Request mid-motion: must wait.
      std::size_t k = 0;
      for (; k < move.size() / 2; ++k) (void)s.step(move[k]);
      ASSERT_TRUE(s.request_params(params(to)));
      TrajectoryPoint prev = s.output();
      int applied_at = -1;
      for (int i = 0; i < 8000 * 4; ++i) {
        const TrajectoryPoint& in = k < move.size() ? move[k++] : move.back();
        const bool pending_before = s.has_pending_params();
        const bool rest_before = s.at_rest();
        const TrajectoryPoint y = s.step(in);
        if (pending_before && !s.has_pending_params()) {
          applied_at = i;
          ASSERT_TRUE(rest_before) << "applied while moving";
          // At rest the output equals the constant input before and after the swap.
          ASSERT_EQ(y.position, prev.position) << to_string(from) << "->" << to_string(to);
          ASSERT_EQ(y.velocity, prev.velocity);
        }
        prev = y;
        if (applied_at >= 0 && i > applied_at + 10) break;
      }
      ASSERT_GE(applied_at, 0) << to_string(from) << "->" << to_string(to) << " never applied";
      EXPECT_EQ(s.params().type, to);
      // The new shaper runs: a new move is shaped by the new design.
      InputShaper ref = prototype(to);
      ref.reset(move.back());
      for (int i = 0; i < 2500; ++i) {
        const TrajectoryPoint in = point(0.02 * i / 2500.0, 0, 0);
        ASSERT_NEAR(s.step(in).position.x(), ref.step(in).position.x(), 1e-15);
      }
    }
  }
}

TEST(InputShaper, StepAndSwapAllocateNothing) {
  const auto move = straight_move(0.1, 2.5, 30.0, 80, kTs, 0.2);
  for (ShaperType t : kAll) {
    InputShaper s(params(t));
    ASSERT_TRUE(s.request_params(params(ShaperType::kRobust)));
    std::size_t allocations = 0;
    {
      test::AllocationScope scope;
      for (const auto& p : move) (void)s.step(p);  // swap happens in the first step
      for (const auto& p : move) (void)s.step(p);
      s.reset(move.front());
      for (const auto& p : move) (void)s.step(p);
      allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0u) << to_string(t);
    EXPECT_EQ(s.params().type, ShaperType::kRobust);
  }
}

TEST(InputShaper, NotchSettlesExactlyOnTheInput) {
  InputShaper s(params(ShaperType::kNotch));
  const auto move = straight_move(0.1, 2.5, 30.0, 80, kTs, 0.0);
  for (const auto& p : move) (void)s.step(p);
  int k = 0;
  while (!s.at_rest() && k < 8000 * 3) {
    (void)s.step(move.back());
    ++k;
  }
  std::printf("notch at rest %.3f s after the input stopped\n", k * kTs);
  EXPECT_TRUE(s.at_rest());
  EXPECT_EQ(s.output().position, move.back().position);
}

}  // namespace
}  // namespace dartcatch::motion
