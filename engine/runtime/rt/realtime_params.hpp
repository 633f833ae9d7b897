#pragma once
// Real-time settings of the engine's threads (resources/config/realtime.yaml,
// docs/configuration.md "realtime.yaml", docs/runtime.md). The control rate itself is
// controller.yaml's `rate`.

#include <cstddef>

#include "common/config_node.hpp"
#include "runtime/rt/bootstrap.hpp"
#include "runtime/rt/periodic_clock.hpp"

namespace dartcatch::runtime {

/// Settings of one thread (bootstrap request without the name, which the code gives).
struct ThreadRtParams {
  int fifo_priority = 0;                 ///< SCHED_FIFO 1..99, 0 = normal scheduling
  int cpu = -1;                          ///< pinned CPU, −1 = any
  std::size_t prefault_stack_bytes = 0;  ///< [bytes]
  long timer_slack_ns = 0;               ///< PR_SET_TIMERSLACK [ns], 0 = kernel default
  /// The bootstrap request of a thread called `name` (memory locking: see RealtimeParams).
  [[nodiscard]] RtRequest request(const char* name, bool lock_memory,
                                  std::size_t prefault_heap_bytes) const;
};

struct RealtimeParams {
  bool lock_memory = true;                              ///< mlockall at the control thread's start
  std::size_t prefault_heap_bytes = 0;                  ///< [bytes]
  OverrunPolicy overrun_policy = OverrunPolicy::kSkip;  ///< of the control cycle
  ThreadRtParams control;                               ///< the 8 kHz control thread
  ThreadRtParams tracking;                              ///< the frame-driven tracking thread
};

/// Reads realtime.yaml; throws ConfigError naming file, key and range.
[[nodiscard]] RealtimeParams parse_realtime_params(const ConfigNode& node);

}  // namespace dartcatch::runtime
