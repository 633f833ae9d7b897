// Periodic and event threads (engine/runtime/rt/executor.hpp). Timing assertions are lenient
// (shared 2-core VM): they check counts that follow from the grid logic, not jitter.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include "rt_test_util.hpp"
#include "runtime/rt/executor.hpp"
#include "runtime/rt/mailbox.hpp"
#include "runtime/rt/spsc_ring.hpp"
#include "support/alloc_counter.hpp"

namespace dartcatch::runtime {
namespace {

using namespace std::chrono_literals;

PeriodicThreadParams params(std::int64_t period_ns, OverrunPolicy policy = OverrunPolicy::kSkip) {
  PeriodicThreadParams p;
  p.period_ns = period_ns;
  p.policy = policy;
  p.rt.thread_name = "dc-test";
  return p;
}

TEST(RtExecutor, RejectsABadPeriodAndDoubleStart) {
  EXPECT_THROW(PeriodicThread(params(0)), std::invalid_argument);
  PeriodicThread t(params(1'000'000));
  t.start([](const CycleTiming&) {});
  EXPECT_TRUE(t.running());
  EXPECT_THROW(t.start([](const CycleTiming&) {}), std::logic_error);
  t.stop();
  EXPECT_FALSE(t.running());
  t.stop();  // idempotent
}

// 1 kHz for 1 s. Pass/fail does not depend on jitter: the grid gives every cycle's deadline
// exactly, cycles + skipped grid points cover the elapsed time, and on this VM at least half of
// the cycles must run.
TEST(RtExecutor, OneSecondAtOneKilohertz) {
  constexpr std::int64_t kPeriod = 1'000'000;
  PeriodicThread t(params(kPeriod));
  struct Seen {
    std::int64_t first_deadline = -1, last_index = -1, bad_grid = 0, bad_index = 0;
    std::int64_t first_wake = 0, last_wake = 0, calls = 0;
  };
  Seen seen;  // written by the cycle thread only, read after stop() (join: happens-before)
  const std::int64_t t0 = monotonic_ns();
  t.start([&](const CycleTiming& c) {
    if (seen.first_deadline < 0) seen.first_deadline = c.deadline_ns - c.index * c.period_ns;
    if (c.deadline_ns != seen.first_deadline + c.index * c.period_ns) ++seen.bad_grid;
    if (c.index != seen.last_index + 1 + c.skipped) ++seen.bad_index;
    seen.last_index = c.index;
    if (seen.calls++ == 0) seen.first_wake = c.wake_ns;
    seen.last_wake = c.wake_ns;
  });
  std::this_thread::sleep_for(1s);
  const PeriodicStats live = t.stats();  // from another thread while running
  t.stop();
  const std::int64_t elapsed = monotonic_ns() - t0;
  const PeriodicStats s = t.stats();
  EXPECT_TRUE(live.running);
  EXPECT_FALSE(s.running);
  EXPECT_EQ(seen.bad_grid, 0) << "deadlines must lie on t0 + k·T";
  EXPECT_EQ(seen.bad_index, 0) << "k advances by 1 + skipped";
  EXPECT_EQ(seen.last_index + 1, s.cycles + s.skipped_cycles);
  const auto grid_points = elapsed / kPeriod;
  EXPECT_GE(s.cycles, grid_points / 2) << "elapsed " << elapsed << " ns";
  EXPECT_LE(s.cycles + s.skipped_cycles, grid_points + 1) << "never more cycles than grid points";
  EXPECT_LE(s.overruns, s.cycles);
  const HistogramSnapshot wake = t.wake_latency().snapshot();
  const HistogramSnapshot cycle = t.cycle_time().snapshot();
  EXPECT_EQ(static_cast<std::int64_t>(wake.count), s.cycles);
  EXPECT_EQ(static_cast<std::int64_t>(cycle.count), s.cycles);
  EXPECT_GE(wake.min_ns, 0) << "a cycle never starts before its deadline";
  // The mean period between actual wakes: T when no grid point is skipped; lenient bounds.
  const double mean_period =
      static_cast<double>(seen.last_wake - seen.first_wake) / static_cast<double>(seen.calls - 1);
  EXPECT_GE(mean_period, 0.5 * kPeriod);
  EXPECT_LE(mean_period, 2.0 * kPeriod);
  std::printf(
      "1 kHz for %.3f s: mean period %.1f µs, %lld cycles, %lld overruns, %lld skipped; "
      "wake latency p50 %.1f µs p99 %.1f µs max %.1f µs\n",
      static_cast<double>(elapsed) * 1e-9, mean_period * 1e-3, static_cast<long long>(s.cycles),
      static_cast<long long>(s.overruns), static_cast<long long>(s.skipped_cycles),
      static_cast<double>(wake.p50()) * 1e-3, static_cast<double>(wake.p99()) * 1e-3,
      static_cast<double>(wake.max_ns) * 1e-3);
}

// Every 10th cycle stalls for 2.5 periods: each such cycle must be counted as an overrun (it
// ends ≥ 1.5 T after the next grid point) and, with kSkip, skip at least one grid point.
TEST(RtExecutor, StallsAreCountedAsOverruns) {
  for (const OverrunPolicy policy : {OverrunPolicy::kSkip, OverrunPolicy::kCatchUp}) {
    constexpr std::int64_t kPeriod = 2'000'000;  // 500 Hz
    PeriodicThread t(params(kPeriod, policy));
    std::int64_t stalls = 0;
    t.start([&](const CycleTiming& c) {
      if (c.index % 10 == 5) {
        ++stalls;
        const std::int64_t until = c.wake_ns + 5 * kPeriod / 2;
        while (monotonic_ns() < until) {
        }
      }
      if (stalls == 8) t.request_stop();
    });
    while (t.running()) std::this_thread::sleep_for(5ms);
    t.stop();
    const PeriodicStats s = t.stats();
    SCOPED_TRACE(std::string(to_string(policy)));
    EXPECT_EQ(stalls, 8);
    EXPECT_GE(s.overruns, 8);
    EXPECT_GE(s.max_consecutive_overruns, 1);
    if (policy == OverrunPolicy::kSkip) {
      EXPECT_GE(s.skipped_cycles, 8);
    } else {
      EXPECT_EQ(s.skipped_cycles, 0);
    }
    const HistogramSnapshot cycle = t.cycle_time().snapshot();
    EXPECT_GE(cycle.max_ns, 5 * kPeriod / 2);
    EXPECT_GE(cycle.count_above(2 * kPeriod), 8u);
  }
}

TEST(RtExecutor, RequestStopFromTheCycleEndsAfterThatCycle) {
  PeriodicThread t(params(200'000));
  std::int64_t calls = 0;
  t.start([&](const CycleTiming&) {
    if (++calls == 50) t.request_stop();
  });
  while (t.running()) std::this_thread::sleep_for(1ms);
  t.stop();
  EXPECT_EQ(calls, 50);
  EXPECT_EQ(t.stats().cycles, 50);
}

TEST(RtExecutor, StopIsPromptAndRestartWorks) {
  constexpr std::int64_t kPeriod = 50'000'000;  // 20 Hz: stop waits at most ≈ one period
  PeriodicThread t(params(kPeriod));
  std::atomic<int> calls{0};
  t.start([&](const CycleTiming&) { calls.fetch_add(1, std::memory_order_relaxed); });
  std::this_thread::sleep_for(120ms);
  const std::int64_t t0 = monotonic_ns();
  t.stop();
  const std::int64_t took = monotonic_ns() - t0;
  EXPECT_LT(took, kPeriod + 500'000'000) << "stop() took " << took << " ns";
  EXPECT_GE(calls.load(), 1);
  // A second start clears the counters.
  t.start([&](const CycleTiming&) { calls.fetch_add(1, std::memory_order_relaxed); });
  EXPECT_EQ(t.stats().cycles, 0);
  t.stop();
}

// The executor's own part of a cycle (timer, clock reads, histograms, counters) and a realistic
// cycle body (mailbox fetch, ring push) allocate nothing: counted on the cycle's thread from
// cycle 10 to cycle 10 + N, which includes the loop between the calls.
TEST(RtExecutor, CyclesAllocateNothing) {
  struct Setpoint {
    std::array<double, 9> x{};
  };
  struct Sample {
    std::int64_t index = 0;
    double value = 0.0;
  };
  const std::int64_t n = static_cast<std::int64_t>(test::iterations(2'000));
  auto mailbox = std::make_unique<Mailbox<Setpoint>>();
  auto ring = std::make_unique<SpscRing<Sample, 256>>();
  PeriodicThread t(params(100'000));  // 10 kHz
  std::optional<test::AllocationScope> scope;
  std::size_t allocations = 9999;
  double sum = 0.0;
  t.start([&](const CycleTiming& c) {
    if (c.index >= 10 && !scope) scope.emplace();
    if (mailbox->fetch()) sum += mailbox->value().x[0];
    (void)ring->push(Sample{c.index, sum});
    if (scope && c.index >= 10 + n) {
      allocations = scope->count();
      t.request_stop();
    }
  });
  Sample s;
  for (int i = 0; t.running(); ++i) {
    mailbox->write(Setpoint{{static_cast<double>(i)}});
    while (ring->pop(s)) {
    }
    std::this_thread::sleep_for(200us);
  }
  t.stop();
  EXPECT_EQ(allocations, 0u) << "over " << n << " cycles";
}

TEST(RtExecutor, BootstrapReportIsAvailableAfterStart) {
  PeriodicThreadParams p = params(1'000'000);
  p.rt.cpu = 0;
  p.rt.prefault_stack_bytes = 64 * 1024;
  PeriodicThread t(p);
  t.start([](const CycleTiming&) {});
  const RtReport& r = t.rt_report();
  EXPECT_TRUE(r.name.requested);
  EXPECT_TRUE(r.name.granted) << r.summary();
  EXPECT_TRUE(r.affinity.requested);
  EXPECT_TRUE(r.stack_prefault.granted) << r.summary();
  EXPECT_FALSE(r.fifo.requested);
  EXPECT_FALSE(r.memory_lock.requested);
  t.stop();
}

TEST(RtEventThread, NotificationsAreCoalescedAndNoneIsLost) {
  EventThreadParams p;
  p.rt.thread_name = "dc-events";
  EventThread t(p);
  std::atomic<std::uint64_t> events{0};
  std::atomic<std::uint64_t> calls{0};
  t.start([&](const EventWake& w) {
    EXPECT_FALSE(w.timed_out);
    events.fetch_add(w.events, std::memory_order_relaxed);
    calls.fetch_add(1, std::memory_order_relaxed);
  });
  constexpr std::uint64_t kN = 2'000;
  for (std::uint64_t i = 0; i < kN; ++i) {
    t.notify();
    if (i % 100 == 0) std::this_thread::sleep_for(100us);
  }
  for (int i = 0; i < 2'000 && events.load() < kN; ++i) std::this_thread::sleep_for(1ms);
  t.stop();
  EXPECT_EQ(events.load(), kN);
  EXPECT_LE(calls.load(), kN);
  EXPECT_GE(calls.load(), 1u);
  const EventStats s = t.stats();
  EXPECT_EQ(s.notifications, kN);
  EXPECT_EQ(s.wakes, calls.load());
  EXPECT_EQ(s.timeouts, 0u);
  EXPECT_EQ(t.handler_time().snapshot().count, calls.load());
}

TEST(RtEventThread, TimeoutWakesTheHandlerWhenSilent) {
  EventThreadParams p;
  p.timeout_ns = 5'000'000;  // 5 ms
  EventThread t(p);
  std::atomic<std::uint64_t> timeouts{0};
  t.start([&](const EventWake& w) {
    if (w.timed_out) {
      EXPECT_EQ(w.events, 0u);
      timeouts.fetch_add(1, std::memory_order_relaxed);
    }
  });
  for (int i = 0; i < 2'000 && timeouts.load() < 3; ++i) std::this_thread::sleep_for(1ms);
  t.stop();
  EXPECT_GE(timeouts.load(), 3u);
  EXPECT_EQ(t.stats().timeouts, timeouts.load());
  EXPECT_FALSE(t.running());
}

// The control thread hands camera frames to the tracking thread: notify() from a real-time
// cycle allocates nothing and takes no lock, and every notification reaches the handler.
TEST(RtEventThread, NotifyFromAPeriodicCycleAllocatesNothing) {
  EventThreadParams ep;
  ep.timeout_ns = 0;  // no timeout: stop() must still end the wait
  EventThread events(ep);
  std::atomic<std::uint64_t> handled{0};
  events.start([&](const EventWake& w) { handled.fetch_add(w.events, std::memory_order_relaxed); });
  const std::int64_t n = static_cast<std::int64_t>(test::iterations(2'000));
  PeriodicThread t(params(100'000));  // 10 kHz
  std::optional<test::AllocationScope> scope;
  std::size_t allocations = 9999;
  std::atomic<std::uint64_t> sent{0};  // cycles skipped after an overrun notify nothing
  t.start([&](const CycleTiming& c) {
    if (c.index >= 10 && !scope) scope.emplace();
    if (c.index >= 10) {
      events.notify();
      sent.fetch_add(1, std::memory_order_relaxed);
    }
    if (scope && c.index >= 10 + n) {
      allocations = scope->count();
      t.request_stop();
    }
  });
  while (t.running()) std::this_thread::sleep_for(1ms);
  t.stop();
  const std::uint64_t expected = sent.load();
  EXPECT_GT(expected, 0u);
  for (int i = 0; i < 2'000 && handled.load() < expected; ++i) std::this_thread::sleep_for(1ms);
  events.stop();
  EXPECT_EQ(allocations, 0u) << "over " << n << " cycles";
  EXPECT_EQ(handled.load(), expected);
  EXPECT_EQ(events.stats().notifications, expected);
  EXPECT_FALSE(events.running());
}

}  // namespace
}  // namespace dartcatch::runtime
