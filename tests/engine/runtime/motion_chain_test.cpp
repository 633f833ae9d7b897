// The motion and control chain (motion_chain.hpp): the one wiring of OTG → input shaper → PD+
// that the catch core's ControlStage and LockstepLoop share.

#include "runtime/motion_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/catch_stages.hpp"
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

/// The simulated robot powered up at home (its encoders read zero there), moved to `pose` and
/// at rest: the motors' angles and its true pose.
struct Stand {
  CableVector motor_angle;
  Pose pose;
};
Stand stand_at(const Pose& pose) {
  LockstepLoop loop(test::shipped_config());
  loop.reset(test::shipped_config().runtime.home);
  for (int k = 0; k < 24000; ++k) (void)loop.step(pose);  // 3 s: there and at rest
  return {loop.plant().motor_angle(), loop.plant().pose()};
}

TEST(MotionChain, HomingWithTheEncodersReferenceFindsTheBoardWhereItStands) {
  // runtime.yaml homing.motor_angles: what the encoders read at home. A master that starts with
  // the board elsewhere (a step that ended away from home, the brakes holding it) finds it there
  // by the forward kinematics, instead of taking its pose for home.
  const Pose home = test::shipped_config().runtime.home;
  const CableVector at_home = CableVector::Zero();  // powered up at home
  const Stand elsewhere = stand_at(Pose(0.04, -0.03, 0.15));
  MotionChain chain(test::shipped_config());
  const Pose found = chain.home(home, at_home, elsewhere.motor_angle);
  EXPECT_LT((found - elsewhere.pose).head<2>().norm(), 1e-5) << found.transpose();
  EXPECT_NEAR(found.z(), elsewhere.pose.z(), 1e-4);
  EXPECT_GT((found - home).head<2>().norm(), 0.04);
  EXPECT_TRUE(chain.step().shaped.position.isApprox(found, 1e-12));  // resting there
  // Without the reference the board is taken to stand at home, wherever it is.
  const Pose assumed = chain.home(home, std::nullopt, elsewhere.motor_angle);
  EXPECT_TRUE(assumed.isApprox(home, 1e-12));
  // The reference at home itself gives home back.
  EXPECT_LT((chain.home(home, at_home, at_home) - home).norm(), 1e-9);
}

TEST(ControlStage, TheHomingReadsTheEncodersOfTheDrivesFirstAnswer) {
  // A robot's bus has not answered when the engine is built: its feedback is all zeros then.
  // Homed on those zeros, a robot whose encoders read anything else (a real drive's counts, a
  // simulator that moved since it powered up) would be taken for standing far from home. The
  // homing waits for the first fresh feedback instead.
  const config::Config c = test::shipped_config();
  ControlStage stage(c);
  stage.reset(cia402::TxArray{}, CatchState::kDisabled, false);
  // The encoders of a robot powered up at home and moved since (or a drive's arbitrary counts).
  const Stand moved = stand_at(Pose(0.04, -0.03, 0.15));
  cia402::TxArray tx{};
  for (int i = 0; i < cia402::kAxes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    tx[k].statusword = 0x0040;  // switch on disabled
    tx[k].position = static_cast<std::int32_t>(std::llround(
        moved.motor_angle[i] * static_cast<double>(c.drives.encoder_counts) / (2.0 * M_PI)));
  }
  const ControlRecord& r = stage.step(0.0, tx, true, TrackingMessage{}, 0, false);
  EXPECT_LT((r.control.pose - c.runtime.home).norm(), 1e-6) << r.control.pose.transpose();
  // The same feedback after a homing on fresh zeros: the counts are taken for a move.
  ControlStage eager(c);
  eager.reset(cia402::TxArray{}, CatchState::kDisabled, true);
  const ControlRecord& e = eager.step(0.0, tx, true, TrackingMessage{}, 0, false);
  EXPECT_GT((e.control.pose - c.runtime.home).head<2>().norm(), 0.01) << e.control.pose.transpose();
}

}  // namespace
}  // namespace dartcatch::runtime
