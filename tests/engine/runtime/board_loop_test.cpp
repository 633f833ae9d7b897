// The outer loop of the board seen by the cameras (board_loop.hpp) on a plant whose board is seen
// a fixed offset d from the measured pose, and whose controller stops a fixed standstill error s
// short of its set-point: it learns Δ = d and I = s while the set-point rests, holds Δ while the
// set-point moves or the robot stops, never steps the controller's set-point faster than its
// rate limit, and clamps and counts an offset too large.

#include "runtime/board_loop.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

constexpr double kCycle = 1.0 / 8000.0;
constexpr double kFrame = 1.0 / 360.0;

struct LoopRun {
  OuterLoopParams params = test::shipped_config().runtime.outer_loop;
  BoardOuterLoop loop{params};
  Pose d = Pose(0.002, -0.001, 0.005);  // the board seen this far from the measured pose
  Pose standstill = Pose::Zero();       // the controller stops this short of its set-point
  double t = 0.0, next_frame = 0.0;
  double max_step = 0.0, max_angle_step = 0.0;
  std::array<Pose, 32> seen_queue{};  // the measured pose of the last 32 cycles
  Pose seen_then = Pose::Zero();
  long cycle = 0;

  /// Runs `seconds` with the set-point x_d (at rest or not), the robot following or not.
  void run(double seconds, const Pose& x_d, bool at_rest, bool following = true) {
    // x_d rests while the generator's target is x_d itself; else the target is 50 mm on.
    const Pose target = at_rest ? x_d : Pose(x_d + Pose(0.05, 0.0, 0.0));
    const double end = t + seconds;
    while (t < end) {
      // The controller: the measured pose is its set-point x_d + offset, short by the standstill
      // error; the cameras see the board d away from it, in a frame exposed 4 ms ago (the
      // cameras' latency).
      const Pose measured = x_d + loop.offset() - standstill;
      BoardSighting s;
      const bool frame = t >= next_frame;
      if (frame) {
        next_frame += kFrame;
        s.capture_time = t - 0.004;
        s.pose = seen_then - d;
      }
      seen_queue[static_cast<std::size_t>(cycle % 32)] = measured;
      seen_then = seen_queue[static_cast<std::size_t>((cycle + 1) % 32)];  // 32 cycles = 4 ms ago
      ++cycle;
      const Pose before = loop.offset();
      const Pose& after = loop.step(t, x_d, target, measured, frame ? &s : nullptr, following);
      max_step = std::max(max_step, (after - before).head<2>().cwiseAbs().maxCoeff());
      max_angle_step = std::max(max_angle_step, std::abs(after[2] - before[2]));
      t += kCycle;
    }
  }
};

TEST(BoardOuterLoop, LearnsTheOffsetWhileTheSetPointRests) {
  LoopRun r;
  ASSERT_TRUE(r.params.enabled) << "the outer loop is on in the shipped configuration";
  r.run(0.5, Pose(0.01, 0.02, 0.1), true);
  EXPECT_LT((r.loop.offset() - r.d).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(r.loop.standstill().cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GT(r.loop.updates(), 50u);
  EXPECT_EQ(r.loop.clamps(), 0u);
  // Never faster than the rate limit.
  EXPECT_LE(r.max_step, r.params.max_rate * kCycle * (1 + 1e-9));
  EXPECT_LE(r.max_angle_step, r.params.max_angular_rate * kCycle * (1 + 1e-9));
}

TEST(BoardOuterLoop, TheStandstillIntegratorTakesUpTheControllersStandstillError) {
  LoopRun r;
  ASSERT_GT(r.params.standstill_time_constant, 0.0);
  r.standstill = Pose(0.0003, -0.0001, 0.0075);  // stiction after a catch's move
  r.run(0.6, Pose(0.03, -0.1, 0.5), true);
  EXPECT_LT((r.loop.learnt() - r.d).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((r.loop.standstill() - r.standstill).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((r.loop.offset() - r.d - r.standstill).cwiseAbs().maxCoeff(), 1e-6);
  // A move restarts it: the friction of the next rest is its own.
  r.run(0.01, Pose(0.0, 0.0, 0.0), false);
  EXPECT_EQ(r.loop.standstill(), Pose::Zero());
  // Off (τ = 0): no integrator.
  LoopRun off;
  off.params.standstill_time_constant = 0.0;
  off.loop = BoardOuterLoop(off.params);
  off.standstill = r.standstill;
  off.run(0.6, Pose(0.03, -0.1, 0.5), true);
  EXPECT_EQ(off.loop.standstill(), Pose::Zero());
}

TEST(BoardOuterLoop, HoldsWhileTheSetPointMovesAndUntilItHasRestedStillTime) {
  LoopRun r;
  r.run(0.5, Pose::Zero(), true);
  const Pose learnt = r.loop.learnt();
  // A move: the cables stretch under the acceleration; the fits must not count.
  r.d = Pose(0.004, 0.0, 0.0);
  r.run(0.05, Pose(0.05, 0.0, 0.0), false);
  EXPECT_EQ(r.loop.learnt(), learnt);
  // Rest again: nothing in the first still_time (its frames were exposed during the move).
  const std::uint64_t updates = r.loop.updates();
  r.run(r.params.still_time * 0.9, Pose(0.05, 0.0, 0.0), true);
  EXPECT_EQ(r.loop.updates(), updates);
  r.run(0.5, Pose(0.05, 0.0, 0.0), true);
  EXPECT_NEAR(r.loop.offset()[0], 0.004, 1e-6);
}

TEST(BoardOuterLoop, AStopOrADisabledRobotNeverMovesTheOffset) {
  LoopRun r;
  r.run(0.3, Pose::Zero(), true);
  const Pose learnt = r.loop.offset();
  r.d = Pose(-0.003, 0.002, 0.0);
  r.run(0.3, Pose::Zero(), true, /*following=*/false);
  EXPECT_EQ(r.loop.offset(), learnt);
}

TEST(BoardOuterLoop, AnOffsetBeyondTheLimitIsClampedAndCounted) {
  LoopRun r;
  r.d = Pose(0.03, 0.0, 0.0);  // 30 mm: no registration error but a fault to find
  r.run(1.0, Pose::Zero(), true);
  EXPECT_NEAR(r.loop.learnt().head<2>().norm(), r.params.max_offset, 1e-9);
  EXPECT_GT(r.loop.clamps(), 0u);
}

TEST(BoardOuterLoop, OffDoesNothingAndStepDoesNotAllocate) {
  LoopRun r;
  r.params.enabled = false;
  BoardOuterLoop off(r.params);
  BoardSighting s;
  s.pose = Pose(0.01, 0.0, 0.0);
  test::AllocationScope scope;
  for (int k = 0; k < 1000; ++k) {
    (void)off.step(k * kCycle, Pose::Zero(), Pose::Zero(), Pose::Zero(), &s, true);
    (void)r.loop.step(k * kCycle, Pose::Zero(), Pose::Zero(), Pose::Zero(), &s, true);
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_EQ(off.offset(), Pose::Zero());
}

}  // namespace
}  // namespace dartcatch::runtime
