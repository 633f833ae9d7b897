#pragma once
// The front end's commands to the control thread and their answers (docs/runtime.md
// "Commands"): a front end thread queues a command and sleeps on a futex until the control
// thread has answered it (or a timeout); the control thread pops commands at the start of a
// cycle and answers wait-free — three atomic stores and one non-blocking futex wake.

#include <atomic>
#include <cstdint>
#include <mutex>

#include "runtime/catch_supervisor.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/rt/spsc_ring.hpp"

namespace dartcatch::runtime {

/// One command for the control thread. Trivially copyable.
struct EngineCommand {
  enum class Kind : std::uint8_t {
    kOperator,      ///< `op` (with `target` for an arm) to the state machine
    kThrowNow,      ///< the simulated player throws
    kAutoThrow,     ///< the simulated player's automatic throws on (`flag`) every `value` s, or off
    kStayArmed,     ///< CatchSupervisor::set_stay_armed(`flag`)
    kDartsPerTurn,  ///< the simulated player leaves `value` darts in the board, then pulls them
    kPullDarts,     ///< the simulated player pulls the darts out of the board
  };
  std::uint64_t id = 0;  ///< set by CommandChannel::submit
  Kind kind = Kind::kOperator;
  OperatorCommand op = OperatorCommand::kEnable;
  model::TargetArea target{};
  bool flag = false;
  double value = 0.0;
};

class CommandChannel {
 public:
  static constexpr std::int64_t kAnswerTimeoutNs = 200'000'000;  ///< submit()'s wait [ns]

  /// Any front end thread (serialised here): queues `c` and, when `consumer_running`, waits up
  /// to kAnswerTimeoutNs for its answer. Queued (not an error) when the control thread is not
  /// running — it is taken at start — or has not answered in time; refused when the queue is
  /// full.
  CommandResult submit(EngineCommand c, bool consumer_running);

  /// Control thread: the next command, in order. Wait-free.
  [[nodiscard]] bool pop(EngineCommand& c) noexcept { return queue_.pop(c); }
  /// Control thread: the answer to command `id`; `text` must outlive the answer (a literal or
  /// the state machine's static reason texts). Wait-free.
  void answer(std::uint64_t id, CommandResult::Kind kind, const char* text) noexcept;

 private:
  std::mutex producer_;  ///< the queue has one producer at a time
  std::uint64_t next_id_ = 0;
  SpscRing<EngineCommand, 64> queue_;
  std::atomic<std::uint64_t> answered_id_{0};
  std::atomic<std::uint8_t> answer_kind_{0};
  std::atomic<const char*> answer_text_{""};
  std::atomic<std::uint32_t> answers_{0};  ///< futex word: answers given so far, mod 2³²
};

}  // namespace dartcatch::runtime
