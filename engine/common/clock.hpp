#pragma once
// The engine's one clock (ARCHITECTURE.md principle 4): CLOCK_MONOTONIC in int64 nanoseconds.
// Every time stamp that crosses a thread or a module — camera frame arrival, the hand-over to the
// tracking thread, torques sent, drive bus replies, heartbeats, cycle deadlines — is on it; it is
// the clock std::chrono::steady_clock reads on Linux, but named once here so that no module
// writes its own. Also the calling thread's CPU time, for the compute-time measurements.

#include <cstdint>

namespace dartcatch {

/// CLOCK_MONOTONIC now [ns]. Real-time safe (vDSO, no system call on x86-64 Linux).
[[nodiscard]] std::int64_t monotonic_ns() noexcept;
/// Sleeps until CLOCK_MONOTONIC reaches `deadline_ns` (returns at once if it already has); a
/// signal does not stretch the sleep (TIMER_ABSTIME, retried on EINTR). Real-time safe (a
/// blocking system call, but no allocation and no lock).
void sleep_until_ns(std::int64_t deadline_ns) noexcept;
/// CPU time of the calling thread [s] (CLOCK_THREAD_CPUTIME_ID: not inflated by preemption).
/// Real-time safe.
[[nodiscard]] double thread_cpu_seconds() noexcept;

}  // namespace dartcatch
