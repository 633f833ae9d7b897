#include "runtime/rt/executor.hpp"

#include <chrono>
#include <future>
#include <memory>
#include <stdexcept>

#include "runtime/rt/futex.hpp"

namespace dartcatch::runtime {

// ---- PeriodicThread ---------------------------------------------------------------------------

PeriodicThread::PeriodicThread(PeriodicThreadParams params) : params_(std::move(params)) {
  if (params_.period_ns <= 0) {
    throw std::invalid_argument("PeriodicThread: period must be > 0 ns, got " +
                                std::to_string(params_.period_ns));
  }
}

PeriodicThread::~PeriodicThread() { stop(); }

void PeriodicThread::start(Cycle cycle) {
  if (thread_.joinable()) throw std::logic_error("PeriodicThread::start: already running");
  if (!cycle) throw std::invalid_argument("PeriodicThread::start: empty cycle callable");
  cycle_ = std::move(cycle);
  stop_.store(false, std::memory_order_relaxed);
  cycles_.store(0, std::memory_order_relaxed);
  overruns_.store(0, std::memory_order_relaxed);
  skipped_.store(0, std::memory_order_relaxed);
  consecutive_.store(0, std::memory_order_relaxed);
  max_consecutive_.store(0, std::memory_order_relaxed);
  wake_latency_.reset();
  cycle_time_.reset();
  running_.store(true, std::memory_order_release);

  // Shared, not a local: set_value() may still be returning when start() has returned.
  auto bootstrapped = std::make_shared<std::promise<void>>();
  std::future<void> done = bootstrapped->get_future();
  thread_ = std::thread([this, bootstrapped] {
    report_ = apply_rt_request(params_.rt);
    const std::int64_t first = monotonic_ns() + params_.period_ns;
    bootstrapped->set_value();
    run(first);
  });
  done.wait();  // report_ is written before set_value: readable from here on
}

void PeriodicThread::stop() {
  request_stop();
  if (thread_.joinable()) thread_.join();
}

void PeriodicThread::run(std::int64_t first_deadline_ns) {
  CycleTimer timer(params_.period_ns, params_.policy);
  timer.start(first_deadline_ns);
  while (!stop_.load(std::memory_order_relaxed)) {
    CycleTiming t;
    t.index = timer.index();
    t.deadline_ns = timer.deadline_ns();
    t.skipped = timer.pending_skipped();
    t.period_ns = timer.period_ns();
    std::int64_t now = monotonic_ns();
    if (now < t.deadline_ns) {
      sleep_until_ns(t.deadline_ns);
      now = monotonic_ns();
      if (stop_.load(std::memory_order_relaxed)) break;  // prompt stop after the sleep
    }
    t.wake_ns = now;
    wake_latency_.record(t.wake_ns - t.deadline_ns);

    cycle_(t);

    const std::int64_t end = monotonic_ns();
    cycle_time_.record(end - t.wake_ns);
    (void)timer.complete(end);
    cycles_.store(timer.cycles(), std::memory_order_relaxed);
    overruns_.store(timer.overruns(), std::memory_order_relaxed);
    skipped_.store(timer.skipped_cycles(), std::memory_order_relaxed);
    consecutive_.store(timer.consecutive_overruns(), std::memory_order_relaxed);
    max_consecutive_.store(timer.max_consecutive_overruns(), std::memory_order_relaxed);
  }
  running_.store(false, std::memory_order_release);
}

PeriodicStats PeriodicThread::stats() const noexcept {
  PeriodicStats s;
  s.cycles = cycles_.load(std::memory_order_relaxed);
  s.overruns = overruns_.load(std::memory_order_relaxed);
  s.skipped_cycles = skipped_.load(std::memory_order_relaxed);
  s.consecutive_overruns = consecutive_.load(std::memory_order_relaxed);
  s.max_consecutive_overruns = max_consecutive_.load(std::memory_order_relaxed);
  s.running = running();
  return s;
}

// ---- EventThread ------------------------------------------------------------------------------

EventThread::EventThread(EventThreadParams params) : params_(std::move(params)) {}

EventThread::~EventThread() { stop(); }

void EventThread::start(Handler handler) {
  if (thread_.joinable()) throw std::logic_error("EventThread::start: already running");
  if (!handler) throw std::invalid_argument("EventThread::start: empty handler");
  handler_ = std::move(handler);
  stop_.store(false, std::memory_order_relaxed);
  notifications_.store(0, std::memory_order_relaxed);
  wakes_.store(0, std::memory_order_relaxed);
  timeouts_.store(0, std::memory_order_relaxed);
  handler_time_.reset();
  running_.store(true, std::memory_order_release);

  // Notifications before start() are not replayed: a handler that drains a queue on every call
  // (the tracking thread) finds what arrived meanwhile at the next notification or timeout.
  const std::uint32_t seen = sequence_.load(std::memory_order_acquire);
  auto bootstrapped = std::make_shared<std::promise<void>>();
  std::future<void> done = bootstrapped->get_future();
  thread_ = std::thread([this, bootstrapped, seen] {
    report_ = apply_rt_request(params_.rt);
    bootstrapped->set_value();
    run(seen);
  });
  done.wait();
}

void EventThread::notify() noexcept {
  notifications_.fetch_add(1, std::memory_order_relaxed);
  sequence_.fetch_add(1, std::memory_order_release);
  futex_wake(sequence_);
}

void EventThread::request_stop() noexcept {
  stop_.store(true, std::memory_order_release);
  sequence_.fetch_add(1, std::memory_order_release);
  futex_wake(sequence_);
}

void EventThread::stop() {
  request_stop();
  if (thread_.joinable()) thread_.join();
}

void EventThread::run(std::uint32_t seen) {
  for (;;) {
    std::uint32_t now_seq = sequence_.load(std::memory_order_acquire);
    bool timed_out = false;
    if (now_seq == seen) {
      // Sleeps only while the word still equals `seen` (checked by the kernel), so a notify()
      // between the load and the wait is never lost.
      timed_out = !futex_wait(sequence_, seen, params_.timeout_ns);
      now_seq = sequence_.load(std::memory_order_acquire);
      if (now_seq != seen) timed_out = false;
      if (!timed_out && now_seq == seen) continue;  // spurious wake
    }
    if (stop_.load(std::memory_order_acquire)) break;
    EventWake wake;
    wake.events = now_seq - seen;
    wake.timed_out = timed_out;
    seen = now_seq;

    wake.wake_ns = monotonic_ns();
    handler_(wake);
    handler_time_.record(monotonic_ns() - wake.wake_ns);
    if (wake.timed_out) {
      timeouts_.fetch_add(1, std::memory_order_relaxed);
    } else {
      wakes_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  running_.store(false, std::memory_order_release);
}

EventStats EventThread::stats() const noexcept {
  EventStats s;
  s.notifications = notifications_.load(std::memory_order_relaxed);
  s.wakes = wakes_.load(std::memory_order_relaxed);
  s.timeouts = timeouts_.load(std::memory_order_relaxed);
  s.running = running();
  return s;
}

}  // namespace dartcatch::runtime
