# Real-time settings of the engine's threads (engine/runtime/rt, docs/runtime.md). The control
# rate is controller.yaml's `rate`. Documented in docs/configuration.md ("realtime.yaml").
# Every item is asked for at thread start; what the system refuses is reported, never fatal.

lock_memory: true          # mlockall(MCL_CURRENT | MCL_FUTURE) at the control thread's start (true/false)
prefault_heap: 16777216    # heap allocated, touched and kept in malloc's pool at start [bytes] (0 = off)
overrun_policy: skip       # control cycle after an overrun: skip (re-align to the grid) | catch_up
control:                   # the 8 kHz control thread ("dc-control")
  fifo_priority: 80        # SCHED_FIFO priority [1..99] (0 = normal scheduling)
  cpu: 1                   # pinned to this CPU [index] (-1 = any)
  prefault_stack: 262144   # stack touched at start so the cycle never faults a page [bytes]
  timer_slack: 1           # PR_SET_TIMERSLACK [ns] (Linux default 50000 without SCHED_FIFO; 0 = default)
tracking:                  # the frame-driven tracking thread ("dc-tracking")
  fifo_priority: 70        # SCHED_FIFO priority [1..99] (0 = normal scheduling)
  cpu: 1                   # pinned to this CPU [index] (-1 = any): control's, see docs/runtime.md
  prefault_stack: 262144   # stack touched at start [bytes]
  timer_slack: 1           # PR_SET_TIMERSLACK [ns] (0 = kernel default)
