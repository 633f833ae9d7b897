#include "runtime/rt/periodic_clock.hpp"

namespace dartcatch::runtime {

std::string_view to_string(OverrunPolicy policy) noexcept {
  switch (policy) {
    case OverrunPolicy::kSkip:
      return "skip";
    case OverrunPolicy::kCatchUp:
      return "catch_up";
  }
  return "?";
}

CycleTimer::CycleTimer(std::int64_t period_ns, OverrunPolicy policy) noexcept
    : period_(period_ns < 1 ? 1 : period_ns), policy_(policy) {}

void CycleTimer::start(std::int64_t first_deadline_ns) noexcept {
  deadline_ = first_deadline_ns;
  index_ = 0;
  pending_skipped_ = 0;
  cycles_ = overruns_ = skipped_ = consecutive_ = max_consecutive_ = 0;
}

CycleOutcome CycleTimer::complete(std::int64_t now_ns) noexcept {
  ++cycles_;
  const std::int64_t next = deadline_ + period_;
  CycleOutcome out;
  pending_skipped_ = 0;
  if (now_ns <= next) {  // in time: sleep until the next grid point
    consecutive_ = 0;
    deadline_ = next;
    ++index_;
    return out;
  }
  out.overrun = true;
  out.late_ns = now_ns - next;
  ++overruns_;
  ++consecutive_;
  if (consecutive_ > max_consecutive_) max_consecutive_ = consecutive_;
  if (policy_ == OverrunPolicy::kSkip) {
    // Grid points that have fully passed (next + m·T ≤ now for m = 1..skip) are not run: the
    // next cycle runs at once for the latest passed grid point, late by less than one period.
    const std::int64_t skip = out.late_ns / period_;
    out.skipped = skip;
    skipped_ += skip;
    pending_skipped_ = skip;
    deadline_ = next + skip * period_;
    index_ += 1 + skip;
  } else {  // kCatchUp: every grid point runs, back to back while behind
    deadline_ = next;
    ++index_;
  }
  return out;
}

CycleTiming PeriodicClock::wait() noexcept {
  CycleTiming t;
  t.index = timer_.index();
  t.deadline_ns = timer_.deadline_ns();
  t.skipped = timer_.pending_skipped();
  t.period_ns = timer_.period_ns();
  std::int64_t now = monotonic_ns();
  if (now < t.deadline_ns) {
    sleep_until_ns(t.deadline_ns);
    now = monotonic_ns();
  }
  t.wake_ns = now;
  return t;
}

}  // namespace dartcatch::runtime
