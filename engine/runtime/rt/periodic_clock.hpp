#pragma once
// Absolute-deadline cycle timing on CLOCK_MONOTONIC (docs/runtime.md "Timing and overruns").
//
// Deadlines lie on a fixed grid t_k = t_0 + k·T (never `sleep(T)` after the work, which drifts by
// the work's duration). A cycle *overruns* when it ends after the next grid point t_{k+1}. What
// happens then is the explicit OverrunPolicy:
//
//   kSkip     late by less than one period: the next cycle starts at once (late, no cycle lost).
//             Late by one period or more: the grid points that have fully passed are skipped and
//             counted (skipped_cycles), the next cycle runs at once for the latest passed grid
//             point, and the one after it waits for the next future grid point. Never a burst of
//             catch-up cycles: at most one cycle runs late after an overrun. Used by the 8 kHz
//             control cycle against real drives: a torque computed for a moment already passed is
//             worth nothing, and a burst of back-to-back commands would hit the drive bus at the
//             wrong rate. The cycle learns the skip from CycleTiming::skipped (its k advances by
//             1 + skipped) and can use the real elapsed time.
//   kCatchUp  every grid point gets its cycle: late cycles run back to back until the loop is
//             on the grid again. Keeps k·T exact for a clock-paced simulation whose plant is
//             stepped inside the cycle (simulated time must not lose steps).
//
// consecutive_overruns counts overruns in a row (0 after a cycle that ended in time); the
// watchdog reads it ("N overruns in a row").
//
// CycleTimer is the pure grid logic with injected time (tests run it without sleeping);
// PeriodicClock adds the clock and the sleep. Both: real-time safe (no allocation; the sleep is
// clock_nanosleep(TIMER_ABSTIME), retried on EINTR), single thread.

#include <cstdint>
#include <string_view>

#include "common/clock.hpp"  // monotonic_ns, sleep_until_ns: the one clock

namespace dartcatch::runtime {

enum class OverrunPolicy {
  kSkip,     ///< re-align to the grid, count skipped grid points (the real-time control cycle)
  kCatchUp,  ///< run every late cycle back to back (clock-paced simulation)
};
[[nodiscard]] std::string_view to_string(OverrunPolicy policy) noexcept;

/// What the timer decided after a cycle ended.
struct CycleOutcome {
  bool overrun = false;      ///< the cycle ended after the next grid point
  std::int64_t skipped = 0;  ///< grid points skipped (kSkip, late by ≥ one period), else 0
  std::int64_t late_ns = 0;  ///< end of the cycle − the next grid point [ns] (0 if in time)
};

/// Timing of the cycle about to run (passed to the cycle callable).
struct CycleTiming {
  std::int64_t index = 0;        ///< grid index k of this cycle (t_k = t_0 + k·T), from 0
  std::int64_t deadline_ns = 0;  ///< t_k: when it should have started [ns, CLOCK_MONOTONIC]
  std::int64_t wake_ns = 0;      ///< when it actually started [ns, CLOCK_MONOTONIC]
  std::int64_t skipped = 0;      ///< grid points skipped right before this one (kSkip)
  std::int64_t period_ns = 0;    ///< T [ns]
  /// Time since the previous cycle's grid point, (1 + skipped)·T [s].
  [[nodiscard]] double dt() const noexcept {
    return static_cast<double>((1 + skipped) * period_ns) * 1e-9;
  }
};

/// Pure deadline-grid logic with injected time: no clock, no sleep.
class CycleTimer {
 public:
  /// `period_ns` > 0 (checked by the caller's parameter validation; clamped to ≥ 1 here).
  CycleTimer(std::int64_t period_ns, OverrunPolicy policy) noexcept;

  /// Starts the grid: cycle 0 is due at `first_deadline_ns`. Clears the counters.
  void start(std::int64_t first_deadline_ns) noexcept;
  /// The current cycle ended at `now_ns`: count an overrun if it did so after the next grid
  /// point and move deadline() on as the policy says.
  CycleOutcome complete(std::int64_t now_ns) noexcept;

  [[nodiscard]] std::int64_t deadline_ns() const noexcept { return deadline_; }
  [[nodiscard]] std::int64_t index() const noexcept { return index_; }
  /// Grid points skipped right before the current cycle (0 unless the last one overran, kSkip).
  [[nodiscard]] std::int64_t pending_skipped() const noexcept { return pending_skipped_; }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_; }
  [[nodiscard]] OverrunPolicy policy() const noexcept { return policy_; }

  [[nodiscard]] std::int64_t cycles() const noexcept { return cycles_; }  ///< completed
  [[nodiscard]] std::int64_t overruns() const noexcept { return overruns_; }
  [[nodiscard]] std::int64_t skipped_cycles() const noexcept { return skipped_; }
  [[nodiscard]] std::int64_t consecutive_overruns() const noexcept { return consecutive_; }
  [[nodiscard]] std::int64_t max_consecutive_overruns() const noexcept { return max_consecutive_; }

 private:
  std::int64_t period_;
  OverrunPolicy policy_;
  std::int64_t deadline_ = 0;
  std::int64_t index_ = 0;
  std::int64_t pending_skipped_ = 0;
  std::int64_t cycles_ = 0;
  std::int64_t overruns_ = 0;
  std::int64_t skipped_ = 0;
  std::int64_t consecutive_ = 0;
  std::int64_t max_consecutive_ = 0;
};

/// CycleTimer on CLOCK_MONOTONIC: `start(); for (;;) { t = wait(); work(t); complete(); }`.
class PeriodicClock {
 public:
  PeriodicClock(std::int64_t period_ns, OverrunPolicy policy) noexcept
      : timer_(period_ns, policy) {}

  /// First deadline one period from now.
  void start() noexcept { timer_.start(monotonic_ns() + timer_.period_ns()); }
  /// Sleeps until the current deadline (no sleep if it has passed) and returns its timing.
  [[nodiscard]] CycleTiming wait() noexcept;
  /// The cycle's work is done (reads the clock once).
  CycleOutcome complete() noexcept { return timer_.complete(monotonic_ns()); }
  CycleOutcome complete(std::int64_t now_ns) noexcept { return timer_.complete(now_ns); }

  [[nodiscard]] const CycleTimer& timer() const noexcept { return timer_; }

 private:
  CycleTimer timer_;
};

}  // namespace dartcatch::runtime
