// The motion and control chain (motion_chain.hpp): the one wiring of OTG → input shaper → PD+
// that the catch core's ControlStage and LockstepLoop share.

#include "runtime/motion_chain.hpp"

#include <gtest/gtest.h>

#include "runtime/lockstep_loop.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

const Pose kTarget(0.08, -0.05, 0.3);

TEST(MotionChain, ShapedMoveEndsAShaperDurationAfterTheGenerator) {
  MotionChain chain(test::shipped_config());
  chain.rest_at(Pose::Zero());
  const double dt = test::shipped_config().controller.sample_time;
  long otg_done = -1, rest = -1;
  for (long k = 0; k < 16000 && rest < 0; ++k) {
    const MotionStep& s = chain.plan(kTarget);
    if (otg_done < 0 && s.otg_status == motion::OtgStatus::kFinished) otg_done = k;
    if (otg_done >= 0 && s.at_rest) rest = k;
  }
  ASSERT_GE(otg_done, 0);
  ASSERT_GE(rest, 0);
  // The shaper's last impulse delays the end of the move by its duration (ZV: half a period).
  EXPECT_NEAR(static_cast<double>(rest - otg_done) * dt, chain.shaper().duration(), 1e-3);
  EXPECT_TRUE(chain.step().shaped.position.isApprox(kTarget, 1e-9));
}

TEST(MotionChain, ABypassedShaperPassesTheGeneratorThroughAndResumesAtRest) {
  MotionChain chain(test::shipped_config());
  chain.rest_at(Pose::Zero());
  chain.bypass_shaper();
  ASSERT_TRUE(chain.shaper_bypassed());
  long k = 0;
  for (; k < 16000; ++k) {
    // While the caller forbids it (a catch under way), the bypass holds even at rest.
    const MotionStep& s = chain.plan(kTarget, /*may_resume_shaping=*/false);
    EXPECT_EQ(s.shaped.position, s.otg.position) << "cycle " << k;
    if (s.otg_status == motion::OtgStatus::kFinished) break;
  }
  ASSERT_LT(k, 16000);
  EXPECT_TRUE(chain.step().at_rest);  // unshaped: at rest when the generator is
  EXPECT_TRUE(chain.shaper_bypassed());
  const MotionStep& s = chain.plan(kTarget, /*may_resume_shaping=*/true);
  EXPECT_FALSE(chain.shaper_bypassed());
  EXPECT_TRUE(s.shaped.position.isApprox(kTarget, 1e-12));  // no step where shaping resumes
  EXPECT_TRUE(s.at_rest);
}

TEST(MotionChain, LockstepLoopRunsTheChainsSetPoints) {
  // LockstepLoop's move is the chain's: the same set-points cycle by cycle (its plant only
  // closes the loop through the motor angles).
  LockstepLoop loop(test::shipped_config(), sim::PlantKind::kRigid);
  loop.reset(Pose::Zero());
  MotionChain chain(test::shipped_config());
  chain.rest_at(Pose::Zero());
  for (int k = 0; k < 3000; ++k) {
    const CycleRecord& r = loop.step(kTarget);
    const MotionStep& s = chain.plan(kTarget);
    ASSERT_EQ(r.otg, s.otg_status) << "cycle " << k;
    ASSERT_EQ(r.setpoint_at_rest, s.at_rest) << "cycle " << k;
    ASSERT_EQ(loop.shaper().output().position, s.shaped.position) << "cycle " << k;
  }
}

TEST(MotionChain, PlanAndControlAllocateNothing) {
  MotionChain chain(test::shipped_config());
  chain.rest_at(Pose::Zero());
  control::ControllerOutput out;
  const control::ControllerMeasurement m{CableVector::Zero(), CableVector::Zero()};
  chain.controller().calibrate(Pose::Zero(), CableVector::Zero());
  const test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    (void)chain.plan(kTarget);
    (void)chain.control(m, out);
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace dartcatch::runtime
