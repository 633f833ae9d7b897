#pragma once
// The one real-time bootstrap of a thread (docs/runtime.md "Bootstrap"): memory locking,
// SCHED_FIFO, CPU affinity, thread name and pre-faulting, each asked for and each reported.
// Never fatal: what the system refuses (no CAP_SYS_NICE, RLIMIT_MEMLOCK, a container without
// real-time budget, …) is listed with the errno text, and the caller logs/shows the report and
// runs anyway (the overrun counters then show the price).
//
// Not real-time safe (system calls that may block, std::string): call it once at the start of
// the thread it configures, before its loop.

#include <cstddef>
#include <string>

namespace dartcatch::runtime {

/// What a thread asks for.
struct RtRequest {
  /// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults to disk. Process-wide.
  bool lock_memory = false;
  /// SCHED_FIFO priority 1..99 of the calling thread; 0 = keep the default policy.
  int fifo_priority = 0;
  /// Pin the calling thread to this CPU (pthread_setaffinity_np); −1 = any CPU.
  int cpu = -1;
  /// pthread_setname_np of the calling thread (≤ 15 characters); empty = keep the name.
  std::string thread_name;
  /// prctl(PR_SET_TIMERSLACK) of the calling thread [ns]: how much later than asked the kernel
  /// may end a sleep to coalesce wake-ups (Linux default 50 µs for normal threads; SCHED_FIFO
  /// threads have none). 0 = keep the default.
  long timer_slack_ns = 0;
  /// Touch this much stack now so that the cycle never faults a new stack page [bytes]; 0 = no.
  std::size_t prefault_stack_bytes = 0;
  /// Allocate, touch and free this much heap and keep it in malloc's pool (mallopt: no trimming,
  /// no mmap for large blocks), so that later allocations outside the cycle do not fault [bytes];
  /// 0 = no. Process-wide.
  std::size_t prefault_heap_bytes = 0;
};

/// The outcome of one item of an RtRequest.
struct RtGrant {
  bool requested = false;
  bool granted = false;
  std::string error;  ///< why it was refused (strerror text), empty if granted or not requested
  /// "granted", "refused: <error>" or "not requested".
  [[nodiscard]] std::string describe() const;
};

struct RtReport {
  RtGrant memory_lock;      ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  RtGrant fifo;             ///< pthread_setschedparam(SCHED_FIFO, fifo_priority)
  RtGrant affinity;         ///< pthread_setaffinity_np({cpu})
  RtGrant timer_slack;      ///< prctl(PR_SET_TIMERSLACK, timer_slack_ns)
  RtGrant name;             ///< pthread_setname_np(thread_name)
  RtGrant stack_prefault;   ///< prefault_stack_bytes touched
  RtGrant heap_prefault;    ///< prefault_heap_bytes touched and kept
  int fifo_priority = 0;    ///< as requested
  int cpu = -1;             ///< as requested
  std::string thread_name;  ///< as requested

  /// Every requested item was granted.
  [[nodiscard]] bool all_granted() const;
  /// One line, e.g. "dc-control: mlockall granted; SCHED_FIFO 80 refused: Operation not
  /// permitted; cpu 1 granted; name granted; stack 256 KiB granted; heap not requested".
  [[nodiscard]] std::string summary() const;
};

/// Applies `request` to the calling thread (and, for memory, the process). Never throws for a
/// refusal; every refusal is in the report. Memory locking is refused under ASan/TSan (their
/// shadow memory would be locked: terabytes).
[[nodiscard]] RtReport apply_rt_request(const RtRequest& request);

/// Touches `bytes` of the calling thread's stack below the current frame. Returns false if
/// `bytes` exceeds the headroom it can see (then it touches nothing). Not real-time safe.
bool prefault_stack(std::size_t bytes);
/// Makes malloc keep freed memory (no trim, no mmap for big blocks), then allocates, touches
/// and frees `bytes`. Returns false if the allocation failed. Process-wide; not real-time safe.
bool prefault_heap(std::size_t bytes);

}  // namespace dartcatch::runtime
