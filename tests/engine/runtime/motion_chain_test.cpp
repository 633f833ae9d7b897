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

// Late corrections (freeze_shaped_move): a chain frozen 0.1 s into its move against a plain
// chain that goes on to the same target (`plain`).
MotionChain moving_chain(int cycles) {
  MotionChain chain(test::shipped_config());
  chain.rest_at(Pose::Zero());
  for (int k = 0; k < cycles; ++k) (void)chain.plan(kTarget, false);
  return chain;
}

TEST(MotionChain, AFrozenMoveStaysShapedAndALaterChangeGoesUnshapedOnceTheMoveIsDone) {
  const Pose corrected = kTarget + Pose(0.002, -0.0015, 0.01);
  MotionChain frozen = moving_chain(800), plain = moving_chain(800);
  frozen.freeze_shaped_move(kTarget);
  ASSERT_TRUE(frozen.shaped_move_frozen());
  long k = 0, corrected_from = -1, finished_at = -1;
  for (; k < 16000; ++k) {
    const MotionStep& f = frozen.plan(corrected, false);
    const MotionStep& p = plain.plan(kTarget, false);
    const Pose c = frozen.correction().output().position;
    if (finished_at < 0 && p.otg_status == motion::OtgStatus::kFinished) finished_at = k;
    if (corrected_from < 0 && !c.isZero(0.0)) corrected_from = k;
    // While the move runs, the correction waits (their limits would add up): the plain move.
    if (corrected_from < 0) ASSERT_EQ(f.shaped.position, p.shaped.position) << "cycle " << k;
    // x_d = S(r) + c: the shaped move as it was plus the correction, unshaped.
    ASSERT_LT((f.shaped.position - (p.shaped.position + c)).norm(), 1e-15) << "cycle " << k;
    ASSERT_LT((f.otg.position - (p.otg.position + c)).norm(), 1e-15) << "cycle " << k;
    if (f.at_rest) break;
  }
  ASSERT_LT(k, 16000);
  // From after the generator finished (its next cycle plans it, the one after moves).
  EXPECT_GT(corrected_from, finished_at);
  EXPECT_LE(corrected_from, finished_at + 2);
  EXPECT_TRUE(frozen.step().shaped.position.isApprox(corrected, 1e-12));
  EXPECT_TRUE(frozen.shaped_move_frozen());  // shaping may not resume yet (a catch under way)
  const MotionStep& s = frozen.plan(corrected, true);
  EXPECT_FALSE(frozen.shaped_move_frozen());  // at rest and allowed: plain again, no step
  EXPECT_TRUE(s.shaped.position.isApprox(corrected, 1e-12));
  EXPECT_TRUE(frozen.plan(corrected, true).at_rest);
}

TEST(MotionChain, ALargeLateCorrectionKeepsTheGeneratorsLimits) {
  // A late change of 34 mm and 0.1 rad (a prediction that jumped): the shaper's tail and the
  // correction together stay within motion.yaml's limits, which the controller is made for.
  const config::Config& cfg = test::shipped_config();
  const motion::MotionLimits& l = cfg.motion.limits;
  const Pose corrected = kTarget + Pose(0.030, -0.016, 0.1);
  for (int freeze_at : {600, 1100, 1400}) {  // moving, braking, in the shaper's tail
    MotionChain chain = moving_chain(freeze_at);
    chain.freeze_shaped_move(kTarget);
    double a = 0.0, v = 0.0, alpha = 0.0, omega = 0.0;
    long k = 0;
    for (; k < 16000 && !chain.step().at_rest; ++k) {
      const motion::TrajectoryPoint& x = chain.plan(corrected, false).shaped;
      a = std::max(a, x.acceleration.head<2>().norm());
      v = std::max(v, x.velocity.head<2>().norm());
      alpha = std::max(alpha, std::abs(x.acceleration.z()));
      omega = std::max(omega, std::abs(x.velocity.z()));
    }
    SCOPED_TRACE("frozen at cycle " + std::to_string(freeze_at));
    ASSERT_LT(k, 16000);
    EXPECT_TRUE(chain.step().shaped.position.isApprox(corrected, 1e-12));
    EXPECT_LE(a, l.a_max * (1 + 1e-9));
    EXPECT_LE(v, l.v_max * (1 + 1e-9));
    EXPECT_LE(alpha, l.omega_dot_max * (1 + 1e-9));
    EXPECT_LE(omega, l.omega_max * (1 + 1e-9));
    EXPECT_GT(a, 0.5 * l.a_max);  // the correction did run near its limit
  }
}

TEST(MotionChain, OnlyAShaperWithPositiveImpulsesHasCorrectionLimits) {
  const config::Config& c = test::shipped_config();
  for (const motion::ShaperType t :
       {motion::ShaperType::kZv, motion::ShaperType::kZvd, motion::ShaperType::kEi,
        motion::ShaperType::kRobust, motion::ShaperType::kNone, motion::ShaperType::kNotch}) {
    motion::ShaperParams p = c.shaper;
    p.type = t;
    const motion::InputShaper shaper(p);
    const CorrectionLimits l = correction_limits(c.motion, shaper.design());
    SCOPED_TRACE(std::string(motion::to_string(t)));
    const bool fir_shaper = t != motion::ShaperType::kNone && t != motion::ShaperType::kNotch;
    EXPECT_EQ(l.valid, fir_shaper);
    if (!l.valid) continue;
    const double share = shaper.design().impulses.front().amplitude;
    EXPECT_DOUBLE_EQ(l.params.limits.a_max, share * c.motion.limits.a_max);
    EXPECT_DOUBLE_EQ(l.params.limits.omega_max, share * c.motion.limits.omega_max);
  }
  // No shaper: the chain never freezes (a frozen move would only change the plan).
  config::Config none = c;
  none.shaper.type = motion::ShaperType::kNone;
  MotionChain chain(none);
  chain.rest_at(Pose::Zero());
  (void)chain.plan(kTarget, false);
  chain.freeze_shaped_move(kTarget);
  EXPECT_FALSE(chain.shaped_move_frozen());
}

TEST(MotionChain, AFrozenMoveWithoutALaterChangeIsThePlainMoveToTheBit) {
  MotionChain frozen = moving_chain(800), plain = moving_chain(800);
  frozen.freeze_shaped_move(kTarget);
  for (long k = 0; k < 8000; ++k) {
    ASSERT_EQ(frozen.plan(kTarget, false).shaped.position,
              plain.plan(kTarget, false).shaped.position)
        << "cycle " << k;
    ASSERT_EQ(frozen.step().at_rest, plain.step().at_rest) << "cycle " << k;
  }
}

TEST(MotionChain, AReturnDuringAFrozenMoveTakesTheCorrectionBackThenIsShaped) {
  // A disarm during the catch: the target goes home while a correction runs. The correction goes
  // back to zero, then the move home is the plain chain's, shaped, to the bit.
  const Pose corrected = kTarget + Pose(0.002, -0.0015, 0.01);
  MotionChain frozen = moving_chain(800), plain = moving_chain(800);
  frozen.freeze_shaped_move(kTarget);
  for (int k = 0; k < 1200; ++k) {
    (void)frozen.plan(corrected, false);
    (void)plain.plan(kTarget, false);
  }
  ASSERT_FALSE(frozen.correction().output().position.isZero(0.0));  // a correction under way
  long k = 0;
  for (; k < 2000; ++k) {
    (void)frozen.plan(Pose::Zero(), true);
    // The cycle the correction is back at zero, the frozen move takes the new target.
    const bool back = frozen.correction().output().position.isZero(0.0);
    (void)plain.plan(back ? Pose::Zero() : kTarget, true);
    if (back) break;
  }
  ASSERT_LT(k, 2000);
  ASSERT_GT(k, 10);  // it took the correction's own deceleration
  for (k = 0; k < 16000; ++k) {
    const MotionStep& f = frozen.plan(Pose::Zero(), true);
    const MotionStep& p = plain.plan(Pose::Zero(), true);
    ASSERT_EQ(f.shaped.position, p.shaped.position) << "cycle " << k;
    if (f.at_rest) break;
  }
  ASSERT_LT(k, 16000);
  EXPECT_FALSE(frozen.shaped_move_frozen());
  EXPECT_TRUE(frozen.step().shaped.position.isApprox(Pose::Zero(), 1e-12));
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

TEST(MotionChain, PlanFreezeAndControlAllocateNothing) {
  MotionChain chain(test::shipped_config());
  chain.rest_at(Pose::Zero());
  control::ControllerOutput out;
  const control::ControllerMeasurement m{CableVector::Zero(), CableVector::Zero()};
  chain.controller().calibrate(Pose::Zero(), CableVector::Zero());
  const test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    if (k == 100) chain.freeze_shaped_move(kTarget + Pose(0.001, 0.0, 0.0));
    (void)chain.plan(kTarget);
    (void)chain.control(m, out);
  }
  EXPECT_TRUE(chain.shaped_move_frozen());  // the copy of the generator allocates nothing either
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
