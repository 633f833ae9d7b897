#include "runtime/command_channel.hpp"

#include "runtime/rt/futex.hpp"
#include "runtime/rt/periodic_clock.hpp"

namespace dartcatch::runtime {

CommandResult CommandChannel::submit(EngineCommand c, bool consumer_running) {
  const std::lock_guard lock(producer_);
  c.id = ++next_id_;
  if (!queue_.push(c)) return {CommandResult::Kind::kRefused, "command queue full"};
  if (!consumer_running) {
    return {CommandResult::Kind::kQueued, "the engine is not running: applied at start"};
  }
  const std::int64_t deadline = monotonic_ns() + kAnswerTimeoutNs;
  for (;;) {
    // The futex word first: an answer given after this load changes it, so the wait below
    // returns at once instead of missing the wake.
    const std::uint32_t seen = answers_.load(std::memory_order_acquire);
    if (answered_id_.load(std::memory_order_acquire) >= c.id) break;
    const std::int64_t left = deadline - monotonic_ns();
    if (left <= 0) return {CommandResult::Kind::kQueued, "no answer from the control thread yet"};
    (void)futex_wait(answers_, seen, left);
  }
  return {static_cast<CommandResult::Kind>(answer_kind_.load()), answer_text_.load()};
}

void CommandChannel::answer(std::uint64_t id, CommandResult::Kind kind, const char* text) noexcept {
  answer_kind_.store(static_cast<std::uint8_t>(kind));
  answer_text_.store(text);
  answered_id_.store(id, std::memory_order_release);
  answers_.fetch_add(1, std::memory_order_release);
  futex_wake(answers_);
}

}  // namespace dartcatch::runtime
