#include "runtime/rt/realtime_params.hpp"

namespace dartcatch::runtime {
namespace {

ThreadRtParams parse_thread(const ConfigNode& node) {
  ThreadRtParams p;
  p.fifo_priority = static_cast<int>(node.integer("fifo_priority", 0, 99));
  p.cpu = static_cast<int>(node.integer("cpu", -1, 1023));
  p.prefault_stack_bytes =
      static_cast<std::size_t>(node.integer("prefault_stack", 0, 64L * 1024 * 1024));
  p.timer_slack_ns = node.integer("timer_slack", 0, 1'000'000);
  node.reject_unknown_keys();
  return p;
}

}  // namespace

RtRequest ThreadRtParams::request(const char* name, bool lock_memory,
                                  std::size_t prefault_heap_bytes) const {
  RtRequest r;
  r.lock_memory = lock_memory;
  r.fifo_priority = fifo_priority;
  r.cpu = cpu;
  r.thread_name = name;
  r.prefault_stack_bytes = prefault_stack_bytes;
  r.timer_slack_ns = timer_slack_ns;
  r.prefault_heap_bytes = prefault_heap_bytes;
  return r;
}

RealtimeParams parse_realtime_params(const ConfigNode& node) {
  RealtimeParams p;
  p.lock_memory = node.boolean("lock_memory");
  p.prefault_heap_bytes =
      static_cast<std::size_t>(node.integer("prefault_heap", 0, 1024L * 1024 * 1024));
  p.overrun_policy = node.choice("overrun_policy", {"skip", "catch_up"}) == "skip"
                         ? OverrunPolicy::kSkip
                         : OverrunPolicy::kCatchUp;
  p.control = parse_thread(node.child("control"));
  p.tracking = parse_thread(node.child("tracking"));
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::runtime
