#pragma once
// Linux futexes on a 32-bit atomic word (futex(2), private to the process): the one wait/wake
// primitive of the engine's threads — the tracking thread woken by camera frames
// (EventThread), a front end waiting for the control thread's answer (CommandChannel).
// Waking is real-time safe: one non-blocking system call, no lock, no allocation.

#include <atomic>
#include <cstdint>

namespace dartcatch::runtime {

/// Wakes every thread sleeping on `word`. Non-blocking; real-time safe.
void futex_wake(std::atomic<std::uint32_t>& word) noexcept;

/// Sleeps while `word` == `expected`, at most `timeout_ns` (≤ 0: no limit). false = timed out;
/// true = woken, the word had changed already, or a signal (the caller re-checks the word).
bool futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t expected,
                std::int64_t timeout_ns) noexcept;

}  // namespace dartcatch::runtime
