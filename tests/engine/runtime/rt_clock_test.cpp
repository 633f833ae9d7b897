// Deadline grid and overrun policies (engine/runtime/rt/periodic_clock.hpp). CycleTimer runs on
// injected time, so these results do not depend on the machine's jitter.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdint>
#include <vector>

#include "runtime/rt/periodic_clock.hpp"

namespace dartcatch::runtime {
namespace {

constexpr std::int64_t kP = 125'000;  // 8 kHz [ns]
constexpr std::int64_t kT0 = 1'000'000'000;

TEST(RtClock, InTimeCyclesFollowTheGrid) {
  CycleTimer t(kP, OverrunPolicy::kSkip);
  t.start(kT0);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(t.deadline_ns(), kT0 + k * kP);
    ASSERT_EQ(t.index(), k);
    // The cycle ends anywhere up to (and including) the next grid point: in time.
    const CycleOutcome o = t.complete(t.deadline_ns() + (k % 2 == 0 ? kP / 3 : kP));
    ASSERT_FALSE(o.overrun) << k;
  }
  EXPECT_EQ(t.cycles(), 100);
  EXPECT_EQ(t.overruns(), 0);
  EXPECT_EQ(t.skipped_cycles(), 0);
  EXPECT_EQ(t.consecutive_overruns(), 0);
}

TEST(RtClock, SkipRunsOneLateCycleThenRealigns) {
  CycleTimer t(kP, OverrunPolicy::kSkip);
  t.start(kT0);
  // Cycle 0 ends 0.5 T after the next grid point: overrun, nothing skipped, cycle 1 runs now.
  CycleOutcome o = t.complete(kT0 + kP + kP / 2);
  EXPECT_TRUE(o.overrun);
  EXPECT_EQ(o.skipped, 0);
  EXPECT_EQ(o.late_ns, kP / 2);
  EXPECT_EQ(t.index(), 1);
  EXPECT_EQ(t.deadline_ns(), kT0 + kP);
  // Cycle 1 takes 3.3 T more: grid points 2, 3, 4 have passed (and 5 is still ahead of now).
  const std::int64_t now = kT0 + kP + kP / 2 + 33 * kP / 10;  // = t0 + 4.8 T
  o = t.complete(now);
  EXPECT_TRUE(o.overrun);
  EXPECT_EQ(o.skipped, 2) << "late by 2.8 T after grid point 2: points 2 and 3 are skipped";
  EXPECT_EQ(t.index(), 4) << "the next cycle runs at once, for grid point 4";
  EXPECT_EQ(t.deadline_ns(), kT0 + 4 * kP);
  EXPECT_EQ(t.pending_skipped(), 2);
  EXPECT_LE(t.deadline_ns(), now);
  EXPECT_GT(t.deadline_ns() + kP, now) << "never more than one period behind: no burst";
  EXPECT_EQ(t.consecutive_overruns(), 2);
  // Cycle 4 is short: it ends before grid point 5, the loop sleeps until then.
  o = t.complete(now + kP / 10);
  EXPECT_FALSE(o.overrun);
  EXPECT_EQ(t.deadline_ns(), kT0 + 5 * kP);
  EXPECT_EQ(t.pending_skipped(), 0);
  EXPECT_EQ(t.consecutive_overruns(), 0);
  EXPECT_EQ(t.max_consecutive_overruns(), 2);
  EXPECT_EQ(t.overruns(), 2);
  EXPECT_EQ(t.skipped_cycles(), 2);
  EXPECT_EQ(t.cycles(), 3);
}

TEST(RtClock, CatchUpRunsEveryGridPointBackToBack) {
  CycleTimer t(kP, OverrunPolicy::kCatchUp);
  t.start(kT0);
  // Cycle 0 stalls 3.5 T; then every cycle takes 0.4 T: the loop needs a few back-to-back
  // cycles to get back onto the grid, and none is skipped.
  std::int64_t now = kT0 + 35 * kP / 10;
  CycleOutcome o = t.complete(now);
  EXPECT_TRUE(o.overrun);
  EXPECT_EQ(o.skipped, 0);
  int back_to_back = 0;
  while (t.deadline_ns() < now) {  // the loop would not sleep: a late cycle runs at once
    ++back_to_back;
    now += 4 * kP / 10;
    (void)t.complete(now);
    ASSERT_LT(back_to_back, 100);
  }
  // Grid points 1..5 run late, back to back, each gaining 0.6 T on the 2.5 T backlog; the cycle
  // of point 5 ends at 5.5 T, before point 6, where the loop sleeps again.
  EXPECT_EQ(back_to_back, 5);
  EXPECT_EQ(t.skipped_cycles(), 0);
  EXPECT_EQ(t.index(), t.cycles()) << "kCatchUp: one cycle per grid point";
  EXPECT_EQ(t.deadline_ns(), kT0 + t.index() * kP);
}

// Any sequence of cycle durations: the grid is exact (deadline = t0 + index·T), index =
// cycles + skipped, overruns are counted exactly when a cycle ends after the next grid point,
// and with kSkip the loop is never a whole period behind after a cycle (no bursts).
RC_GTEST_PROP(RtClock, GridInvariantsForAnyDurations, (bool skip)) {
  const auto durations =
      *rc::gen::container<std::vector<std::int64_t>>(rc::gen::inRange<std::int64_t>(0, 6 * kP));
  const OverrunPolicy policy = skip ? OverrunPolicy::kSkip : OverrunPolicy::kCatchUp;
  CycleTimer t(kP, policy);
  t.start(kT0);
  std::int64_t now = kT0;
  std::int64_t overruns = 0, consecutive = 0;
  for (const std::int64_t d : durations) {
    const std::int64_t start = now > t.deadline_ns() ? now : t.deadline_ns();  // sleep if early
    now = start + d;
    const std::int64_t next = t.deadline_ns() + kP;
    const CycleOutcome o = t.complete(now);
    RC_ASSERT(o.overrun == (now > next));
    overruns += o.overrun ? 1 : 0;
    consecutive = o.overrun ? consecutive + 1 : 0;
    RC_ASSERT(t.deadline_ns() == kT0 + t.index() * kP);
    RC_ASSERT(t.index() == t.cycles() + t.skipped_cycles());
    RC_ASSERT(t.consecutive_overruns() == consecutive);
    if (skip) {
      RC_ASSERT(t.deadline_ns() + kP > now);
    } else {
      RC_ASSERT(t.skipped_cycles() == 0);
    }
  }
  RC_ASSERT(t.overruns() == overruns);
}

TEST(RtClock, SleepUntilAnAbsoluteDeadline) {
  const std::int64_t t0 = monotonic_ns();
  sleep_until_ns(t0 + 2'000'000);
  const std::int64_t t1 = monotonic_ns();
  EXPECT_GE(t1 - t0, 2'000'000) << "clock_nanosleep(TIMER_ABSTIME) never returns early";
  sleep_until_ns(t0);  // in the past: returns at once
  EXPECT_LT(monotonic_ns() - t1, 1'000'000'000) << "a past deadline must not sleep";
  EXPECT_EQ(to_string(OverrunPolicy::kSkip), "skip");
  EXPECT_EQ(to_string(OverrunPolicy::kCatchUp), "catch_up");
}

TEST(RtClock, PeriodicClockWaitsForTheDeadline) {
  PeriodicClock clock(1'000'000, OverrunPolicy::kSkip);  // 1 kHz
  clock.start();
  for (int k = 0; k < 20; ++k) {
    const CycleTiming timing = clock.wait();
    ASSERT_GE(timing.wake_ns, timing.deadline_ns) << k;
    ASSERT_EQ(timing.period_ns, 1'000'000);
    ASSERT_NEAR(timing.dt(), 1e-3 * static_cast<double>(1 + timing.skipped), 1e-12);
    (void)clock.complete();
  }
  EXPECT_EQ(clock.timer().cycles(), 20);
  EXPECT_EQ(clock.timer().index(), 20 + clock.timer().skipped_cycles());
}

}  // namespace
}  // namespace dartcatch::runtime
