#include "runtime/rt/bootstrap.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <system_error>

namespace dartcatch::runtime {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

constexpr std::size_t kPage = 4096;
/// Stack kept free below a prefaulted area (the frames of whatever runs next) [bytes].
constexpr std::size_t kStackMargin = 64 * 1024;

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

void set(RtGrant& g, int err) {
  g.requested = true;
  g.granted = err == 0;
  g.error = err == 0 ? std::string{} : errno_text(err);
}

void refuse(RtGrant& g, std::string why) {
  g.requested = true;
  g.granted = false;
  g.error = std::move(why);
}

std::string kib(std::size_t bytes) { return std::to_string(bytes / 1024) + " KiB"; }

// Touches `bytes` of stack in a frame of its own; never inlined so that the area is released
// (and stays mapped, resident) when it returns.
[[gnu::noinline]] void touch_stack(std::size_t bytes) {
  auto* area = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += kPage) area[i] = 0;
  area[bytes - 1] = 0;
}

}  // namespace

std::string RtGrant::describe() const {
  if (!requested) return "not requested";
  return granted ? "granted" : "refused: " + error;
}

bool RtReport::all_granted() const {
  for (const RtGrant* g :
       {&memory_lock, &fifo, &affinity, &timer_slack, &name, &stack_prefault, &heap_prefault}) {
    if (g->requested && !g->granted) return false;
  }
  return true;
}

std::string RtReport::summary() const {
  std::string s = thread_name.empty() ? std::string("thread") : thread_name;
  s += ": mlockall " + memory_lock.describe();
  s += "; SCHED_FIFO " + std::to_string(fifo_priority) + " " + fifo.describe();
  s += "; cpu " + std::to_string(cpu) + " " + affinity.describe();
  s += "; timer slack " + timer_slack.describe();
  s += "; name " + name.describe();
  s += "; stack prefault " + stack_prefault.describe();
  s += "; heap prefault " + heap_prefault.describe();
  return s;
}

bool prefault_stack(std::size_t bytes) {
  if (bytes == 0) return true;
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) return false;
  void* base = nullptr;  // lowest address of the stack
  std::size_t size = 0;
  const int err = pthread_attr_getstack(&attr, &base, &size);
  pthread_attr_destroy(&attr);
  if (err != 0) return false;
  const auto here = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
  const auto low = reinterpret_cast<std::uintptr_t>(base);
  if (here <= low || here - low < bytes + kStackMargin) return false;
  touch_stack(bytes);
  return true;
}

bool prefault_heap(std::size_t bytes) {
  if (bytes == 0) return true;
  // Freed memory stays in the pool and big blocks come from it, not from fresh mmaps.
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_MMAP_MAX, 0);
  auto* block = static_cast<volatile unsigned char*>(std::malloc(bytes));
  if (block == nullptr) return false;
  for (std::size_t i = 0; i < bytes; i += kPage) block[i] = 0;
  std::free(const_cast<unsigned char*>(block));
  return true;
}

RtReport apply_rt_request(const RtRequest& request) {
  RtReport r;
  r.fifo_priority = request.fifo_priority;
  r.cpu = request.cpu;
  r.thread_name = request.thread_name;

  if (!request.thread_name.empty()) {
    set(r.name, pthread_setname_np(pthread_self(), request.thread_name.c_str()));
    if (!r.name.granted && request.thread_name.size() > 15) {
      r.name.error += " (at most 15 characters)";
    }
  }
  if (request.lock_memory) {
    if (kSanitized) {
      refuse(r.memory_lock, "not under a sanitizer (it would lock the shadow memory)");
    } else {
      set(r.memory_lock, mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 0 : errno);
    }
  }
  if (request.prefault_heap_bytes > 0) {
    r.heap_prefault.requested = true;
    r.heap_prefault.granted = prefault_heap(request.prefault_heap_bytes);
    if (!r.heap_prefault.granted)
      r.heap_prefault.error = "cannot allocate " + kib(request.prefault_heap_bytes);
  }
  if (request.cpu >= 0) {
    if (request.cpu >= CPU_SETSIZE) {
      set(r.affinity, EINVAL);
    } else {
      cpu_set_t cpus;
      CPU_ZERO(&cpus);
      CPU_SET(static_cast<std::size_t>(request.cpu), &cpus);
      set(r.affinity, pthread_setaffinity_np(pthread_self(), sizeof(cpus), &cpus));
    }
  }
  if (request.timer_slack_ns > 0) {
    set(r.timer_slack,
        prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(request.timer_slack_ns), 0, 0, 0) == 0
            ? 0
            : errno);
  }
  if (request.fifo_priority != 0) {
    const int lo = sched_get_priority_min(SCHED_FIFO);
    const int hi = sched_get_priority_max(SCHED_FIFO);
    if (request.fifo_priority < lo || request.fifo_priority > hi) {
      refuse(r.fifo, "priority outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    } else {
      sched_param sp{};
      sp.sched_priority = request.fifo_priority;
      set(r.fifo, pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp));
    }
  }
  // Last: with memory locked (MCL_FUTURE), the touched stack pages stay resident.
  if (request.prefault_stack_bytes > 0) {
    r.stack_prefault.requested = true;
    r.stack_prefault.granted = prefault_stack(request.prefault_stack_bytes);
    if (!r.stack_prefault.granted) {
      r.stack_prefault.error = kib(request.prefault_stack_bytes) + " exceeds the stack headroom";
    }
  }
  return r;
}

}  // namespace dartcatch::runtime
