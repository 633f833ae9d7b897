// TrajectoryGenerator API: reset while moving, set-point changes, invalid targets, live
// parameters (validated, applied only at rest, no output jump), no allocation in step(),
// motion.yaml parsing with clear errors.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "otg_test_util.hpp"
#include "support/alloc_counter.hpp"

namespace dartcatch::motion {
namespace {

using testing::run;
using testing::shipped_motion;

TEST(OtgApi, ShippedMotionYaml) {
  const MotionParams& p = shipped_motion();
  EXPECT_EQ(p.limits.v_max, 2.5);
  EXPECT_EQ(p.limits.a_max, 30.0);
  EXPECT_EQ(p.limits.omega_max, 12.0);
  EXPECT_EQ(p.limits.omega_dot_max, 120.0);
  EXPECT_EQ(p.filter.type, JerkFilterType::kFir);  // Sect. 7.2 uses the FIR
  EXPECT_EQ(p.filter.jerk_step, 3000.0);
  EXPECT_EQ(p.filter.iir_order, 3);
  EXPECT_EQ(p.filter.iir_pole, -400.0);
  EXPECT_DOUBLE_EQ(p.sample_time, 125e-6);  // from controller.yaml `rate: 8000`
}

std::string parse_error(const std::string& yaml) {
  try {
    (void)parse_motion_params(ConfigNode::from_string(yaml, "motion.yaml"), 1.0 / 8000.0);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(OtgApi, MotionYamlErrorsNameFileKeyAndRange) {
  const std::string ok_filter =
      "jerk_filter: {type: fir, jerk_step: 3000, iir_order: 3, iir_pole: -400}\n";
  const std::string ok_limits =
      "limits: {v_max: 2.5, a_max: 30, omega_max: 12, omega_dot_max: 120}\n";
  EXPECT_EQ(parse_error(ok_limits + ok_filter), "");
  const std::string e1 = parse_error(
      "limits: {v_max: -1, a_max: 30, omega_max: 12, omega_dot_max: 120}\n" + ok_filter);
  EXPECT_NE(e1.find("motion.yaml"), std::string::npos) << e1;
  EXPECT_NE(e1.find("limits.v_max"), std::string::npos) << e1;
  EXPECT_NE(e1.find("m/s"), std::string::npos) << e1;
  const std::string e2 = parse_error(
      ok_limits + "jerk_filter: {type: fur, jerk_step: 3000, iir_order: 3, iir_pole: -400}\n");
  EXPECT_NE(e2.find("jerk_filter.type"), std::string::npos) << e2;
  const std::string e3 = parse_error(
      ok_limits + "jerk_filter: {type: fir, jerk_step: 10, iir_order: 3, iir_pole: -400}\n");
  EXPECT_NE(e3.find("jerk_filter.jerk_step"), std::string::npos) << e3;
  const std::string e4 = parse_error(ok_limits + ok_filter + "rate: 8000\n");
  EXPECT_NE(e4.find("rate"), std::string::npos) << e4;  // the rate lives in controller.yaml
  const std::string e5 = parse_error(
      ok_limits + "jerk_filter: {type: iir, jerk_step: 3000, iir_order: 3, iir_pole: 400}\n");
  EXPECT_NE(e5.find("jerk_filter.iir_pole"), std::string::npos) << e5;
}

TEST(OtgApi, ConstructorRejectsInvalidParams) {
  MotionParams p = shipped_motion();
  p.limits.a_max = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TrajectoryGenerator{p}, std::invalid_argument);
  p = shipped_motion();
  p.sample_time = 0.0;
  EXPECT_THROW(TrajectoryGenerator{p}, std::invalid_argument);
}

TEST(OtgApi, AtRestOnTheSetPointIsFinishedAndExact) {
  TrajectoryGenerator otg(shipped_motion());
  TrajectoryPoint start;
  start.position = Pose(0.05, -0.02, 0.3);
  otg.reset(start);
  TrajectoryPoint out;
  EXPECT_EQ(otg.step(start.position, out), OtgStatus::kFinished);
  EXPECT_EQ(out.position, start.position);
  EXPECT_TRUE(out.velocity.isZero(0.0));
}

TEST(OtgApi, InvalidTargetKeepsTheLastSetPointAndContinuesSmoothly) {
  TrajectoryGenerator otg(shipped_motion());
  TrajectoryPoint out;
  for (int k = 0; k < 100; ++k) (void)otg.step(Pose(0.1, 0.0, 0.0), out);
  const TrajectoryPoint before = out;
  const double ts = shipped_motion().sample_time;
  EXPECT_EQ(otg.step(Pose(std::nan(""), 0.0, 0.0), out), OtgStatus::kInvalidTarget);
  EXPECT_LT((out.position -
             (before.position + before.velocity * ts + 0.5 * before.acceleration * ts * ts))
                .norm(),
            1e-12);
  const auto s = run(otg, Pose(0.1, 0.0, 0.0), 20000);
  EXPECT_EQ(s.back().status, OtgStatus::kFinished);
  EXPECT_EQ(s.back().out.position, Pose(0.1, 0.0, 0.0));
}

TEST(OtgApi, ResetWhileMovingContinuesTheGivenState) {
  // e.g. taking over from another generator: the output continues (r, v, a) of the state.
  for (const JerkFilterType type :
       {JerkFilterType::kNone, JerkFilterType::kFir, JerkFilterType::kIir}) {
    const MotionParams p = shipped_motion(type);
    const double ts = p.sample_time;
    TrajectoryGenerator otg(p);
    TrajectoryPoint x;
    x.position = Pose(0.02, 0.01, -0.1);
    x.velocity = Pose(1.2, -0.4, 3.0);
    x.acceleration = Pose(-10.0, 5.0, 20.0);
    otg.reset(x);
    TrajectoryPoint out;
    (void)otg.step(Pose(0.2, 0.1, 0.2), out);
    EXPECT_LT(
        (out.position - (x.position + x.velocity * ts + 0.5 * x.acceleration * ts * ts)).norm(),
        1e-9)
        << "filter " << static_cast<int>(type);
    EXPECT_LT((out.velocity - (x.velocity + x.acceleration * ts)).norm(), 1e-6);
    if (type == JerkFilterType::kFir) {  // the acceleration moves by at most the jerk bound
      EXPECT_LE((out.acceleration - x.acceleration).head<2>().norm(),
                2.0 * p.limits.a_max / fir_length(p) + 1e-9);
    }
    const auto s = run(otg, Pose(0.2, 0.1, 0.2), 20000);
    EXPECT_EQ(s.back().status, OtgStatus::kFinished) << "filter " << static_cast<int>(type);
  }
}

TEST(OtgApi, LiveParametersAreValidatedAndAppliedOnlyAtRestWithoutJump) {
  const MotionParams p = shipped_motion(JerkFilterType::kFir);
  TrajectoryGenerator otg(p);
  TrajectoryPoint out;
  for (int k = 0; k < 200; ++k) (void)otg.step(Pose(0.1, 0.0, 0.0), out);

  // Invalid: rejected with a message, nothing pending.
  MotionParams bad = p;
  bad.limits.v_max = 50.0;
  std::string error;
  EXPECT_FALSE(otg.request_params(bad, &error));
  EXPECT_NE(error.find("limits.v_max"), std::string::npos) << error;
  EXPECT_FALSE(otg.has_pending_params());
  bad = p;
  bad.sample_time = 1e-3;
  EXPECT_FALSE(otg.request_params(bad, &error));
  EXPECT_NE(error.find("sample_time"), std::string::npos) << error;

  // Valid while moving: pending, the motion keeps the old limits.
  MotionParams slow = p;
  slow.limits.v_max = 0.5;
  slow.limits.a_max = 5.0;
  slow.filter.type = JerkFilterType::kIir;
  ASSERT_TRUE(otg.request_params(slow, &error)) << error;
  EXPECT_TRUE(otg.has_pending_params());
  TrajectoryPoint prev = out;
  OtgStatus st = OtgStatus::kWorking;
  int k = 0;
  for (; k < 20000 && st != OtgStatus::kFinished; ++k) {
    st = otg.step(Pose(0.1, 0.0, 0.0), out);
    EXPECT_EQ(otg.params().limits.a_max, 30.0);
  }
  ASSERT_EQ(st, OtgStatus::kFinished);
  EXPECT_TRUE(otg.has_pending_params());
  // At rest: the next step applies them, the output does not move.
  prev = out;
  EXPECT_EQ(otg.step(Pose(0.1, 0.0, 0.0), out), OtgStatus::kFinished);
  EXPECT_FALSE(otg.has_pending_params());
  EXPECT_EQ(otg.params().limits.a_max, 5.0);
  EXPECT_EQ(out.position, prev.position);
  EXPECT_TRUE(out.velocity.isZero(0.0));
  EXPECT_TRUE(out.acceleration.isZero(0.0));
  // The next move uses the new limits.
  double a_peak = 0.0;
  double v_peak = 0.0;
  for (int i = 0; i < 40000 && otg.step(Pose(-0.1, 0.0, 0.0), out) != OtgStatus::kFinished; ++i) {
    a_peak = std::max(a_peak, out.acceleration.head<2>().norm());
    v_peak = std::max(v_peak, out.velocity.head<2>().norm());
  }
  EXPECT_LE(a_peak, 5.0 + 1e-9);
  EXPECT_NEAR(v_peak, 0.5, 1e-6);
  EXPECT_EQ(out.position, Pose(-0.1, 0.0, 0.0));
}

TEST(OtgApi, StepAllocatesNothing) {
  for (const JerkFilterType type :
       {JerkFilterType::kNone, JerkFilterType::kFir, JerkFilterType::kIir}) {
    TrajectoryGenerator otg(shipped_motion(type));
    MotionParams next = shipped_motion(JerkFilterType::kIir);
    next.limits.a_max = 20.0;
    ASSERT_TRUE(otg.request_params(next));
    TrajectoryPoint out;
    test::AllocationScope scope;
    for (int k = 0; k < 6000; ++k) {  // moves, a set-point jump, rest, params applied, reset
      const Pose target = k < 1000 ? Pose(0.2, 0.1, 0.5) : Pose(-0.1, 0.05, -0.3);
      (void)otg.step(target, out);
      if (k == 5000) otg.reset(out);
    }
    EXPECT_EQ(scope.count(), 0u) << "filter " << static_cast<int>(type);
    EXPECT_FALSE(otg.has_pending_params());
  }
}

}  // namespace
}  // namespace dartcatch::motion
