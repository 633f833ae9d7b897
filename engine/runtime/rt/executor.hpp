#pragma once
// Threads of the engine (docs/runtime.md "Threads"):
//
//   PeriodicThread  runs `cycle(const CycleTiming&)` every period on its own thread: bootstrap
//                   (RtRequest), absolute deadlines (PeriodicClock, explicit OverrunPolicy),
//                   wake-latency and cycle-time histograms, counters. The control cycle.
//   EventThread     runs `handler(const EventWake&)` each time notify() is called (camera frames)
//                   or when no notification came for a timeout. The tracking thread: notify()
//                   is wait-free (an atomic increment and a FUTEX_WAKE), so the control thread
//                   and the NatNet receiver thread can hand a frame and wake it at once.
//
// The callable is stored once at start() (std::function: may allocate there, never per cycle);
// calling it each cycle allocates nothing. What the callable does per cycle must itself be
// real-time safe for the control thread (tests/engine/runtime/rt_executor_test.cpp proves the
// executor's own part allocates nothing). Stats and histograms are readable from any thread
// while the thread runs (relaxed atomics).
//
// start(), stop(), the destructor: not real-time safe, called from a supervising thread (never
// from inside the callable; request_stop() is the callable's way out).

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "runtime/rt/bootstrap.hpp"
#include "runtime/rt/latency_histogram.hpp"
#include "runtime/rt/periodic_clock.hpp"

namespace dartcatch::runtime {

struct PeriodicThreadParams {
  std::int64_t period_ns = 125'000;  ///< T [ns] (8 kHz: 125 µs), > 0
  OverrunPolicy policy = OverrunPolicy::kSkip;
  RtRequest rt;  ///< bootstrap of the thread
};

/// Counters of a PeriodicThread (a relaxed snapshot).
struct PeriodicStats {
  std::int64_t cycles = 0;                    ///< cycles run
  std::int64_t overruns = 0;                  ///< cycles that ended after the next grid point
  std::int64_t skipped_cycles = 0;            ///< grid points skipped (kSkip)
  std::int64_t consecutive_overruns = 0;      ///< overruns in a row, now (watchdog input)
  std::int64_t max_consecutive_overruns = 0;  ///< longest run of overruns so far
  bool running = false;
};

class PeriodicThread {
 public:
  using Cycle = std::function<void(const CycleTiming&)>;

  /// Throws std::invalid_argument if period_ns ≤ 0.
  explicit PeriodicThread(PeriodicThreadParams params);
  ~PeriodicThread();  ///< stop()
  PeriodicThread(const PeriodicThread&) = delete;
  PeriodicThread& operator=(const PeriodicThread&) = delete;

  /// Starts the thread: bootstrap, then `cycle` every period from one period after start()
  /// returns. Returns once the bootstrap is done (rt_report() is then valid). Clears the
  /// counters and histograms. Throws std::logic_error if already running.
  void start(Cycle cycle);
  /// Asks the loop to end after the current cycle. Any thread, also the callable. Non-blocking.
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  /// request_stop() and join: returns within about one period plus one cycle. Idempotent. Not
  /// from the callable's thread.
  void stop();
  [[nodiscard]] bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  /// What the bootstrap got (valid after start() returned).
  [[nodiscard]] const RtReport& rt_report() const noexcept { return report_; }
  [[nodiscard]] PeriodicStats stats() const noexcept;
  /// Actual start of each cycle − its deadline [ns].
  [[nodiscard]] const LatencyHistogram& wake_latency() const noexcept { return wake_latency_; }
  /// Duration of each cycle() call [ns].
  [[nodiscard]] const LatencyHistogram& cycle_time() const noexcept { return cycle_time_; }
  [[nodiscard]] const PeriodicThreadParams& params() const noexcept { return params_; }

 private:
  void run(std::int64_t first_deadline_ns);

  PeriodicThreadParams params_;
  Cycle cycle_;
  RtReport report_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::int64_t> cycles_{0};
  std::atomic<std::int64_t> overruns_{0};
  std::atomic<std::int64_t> skipped_{0};
  std::atomic<std::int64_t> consecutive_{0};
  std::atomic<std::int64_t> max_consecutive_{0};
  LatencyHistogram wake_latency_;
  LatencyHistogram cycle_time_;
};

struct EventThreadParams {
  /// The handler also runs when no notify() came for this long (watchdogs) [ns]; ≤ 0 = never.
  std::int64_t timeout_ns = 0;
  RtRequest rt;  ///< bootstrap of the thread
};

/// Why an EventThread's handler runs.
struct EventWake {
  std::uint64_t events = 0;  ///< notify() calls since the previous handler call (0: timeout)
  bool timed_out = false;    ///< no notify() for timeout_ns
  std::int64_t wake_ns = 0;  ///< CLOCK_MONOTONIC at the start of the handler call [ns]
};

struct EventStats {
  std::uint64_t notifications = 0;  ///< notify() calls
  std::uint64_t wakes = 0;          ///< handler calls for events
  std::uint64_t timeouts = 0;       ///< handler calls for timeouts
  bool running = false;
};

class EventThread {
 public:
  using Handler = std::function<void(const EventWake&)>;

  explicit EventThread(EventThreadParams params);
  ~EventThread();  ///< stop()
  EventThread(const EventThread&) = delete;
  EventThread& operator=(const EventThread&) = delete;

  /// Starts the thread (bootstrap first; returns once it is done). Throws std::logic_error if
  /// already running.
  void start(Handler handler);
  /// Wakes the thread; notifications that arrive while the handler runs are coalesced into the
  /// next call (EventWake::events). Any thread, any number of them. Real-time safe: no lock, no
  /// allocation — one atomic increment and one non-blocking futex(FUTEX_WAKE) system call.
  void notify() noexcept;
  /// Any thread, also the handler. Non-blocking.
  void request_stop() noexcept;
  /// request_stop() and join (the handler call in progress finishes first). Idempotent.
  void stop();
  [[nodiscard]] bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  [[nodiscard]] const RtReport& rt_report() const noexcept { return report_; }
  [[nodiscard]] EventStats stats() const noexcept;
  /// Duration of each handler call [ns].
  [[nodiscard]] const LatencyHistogram& handler_time() const noexcept { return handler_time_; }

 private:
  void run(std::uint32_t seen);

  EventThreadParams params_;
  Handler handler_;
  RtReport report_;
  std::thread thread_;
  /// The futex word: notify() calls (and stop requests) so far, modulo 2³². The thread sleeps
  /// in FUTEX_WAIT while it equals the count it has handled (bounded by timeout_ns).
  std::atomic<std::uint32_t> sequence_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> notifications_{0};
  std::atomic<std::uint64_t> wakes_{0};
  std::atomic<std::uint64_t> timeouts_{0};
  LatencyHistogram handler_time_;
};

}  // namespace dartcatch::runtime
