// realtime.yaml (engine/runtime/rt/realtime_params.hpp): the shipped values and the errors.

#include <gtest/gtest.h>

#include <string>

#include "runtime/rt/realtime_params.hpp"
#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

const char* const kYaml = R"(
lock_memory: true
prefault_heap: 1048576
overrun_policy: catch_up
control:
  fifo_priority: 80
  cpu: 1
  prefault_stack: 262144
  timer_slack: 1
tracking:
  fifo_priority: 0
  cpu: -1
  prefault_stack: 0
  timer_slack: 0
)";

TEST(RtParams, ShippedConfigurationUsesSkipAndFifo) {
  const RealtimeParams& p = test::shipped_config().realtime;
  EXPECT_EQ(p.overrun_policy, OverrunPolicy::kSkip) << "docs/runtime.md: the 8 kHz cycle skips";
  EXPECT_TRUE(p.lock_memory);
  EXPECT_GT(p.control.fifo_priority, p.tracking.fifo_priority) << "control must preempt tracking";
}

TEST(RtParams, ParsesEveryKeyIntoTheRequest) {
  const RealtimeParams p = parse_realtime_params(ConfigNode::from_string(kYaml, "test.yaml"));
  EXPECT_TRUE(p.lock_memory);
  EXPECT_EQ(p.prefault_heap_bytes, 1048576u);
  EXPECT_EQ(p.overrun_policy, OverrunPolicy::kCatchUp);
  EXPECT_EQ(p.control.fifo_priority, 80);
  EXPECT_EQ(p.control.cpu, 1);
  EXPECT_EQ(p.control.prefault_stack_bytes, 262144u);
  EXPECT_EQ(p.tracking.cpu, -1);
  const RtRequest q = p.control.request("dc-control", p.lock_memory, p.prefault_heap_bytes);
  EXPECT_TRUE(q.lock_memory);
  EXPECT_EQ(q.fifo_priority, 80);
  EXPECT_EQ(q.cpu, 1);
  EXPECT_EQ(q.thread_name, "dc-control");
  EXPECT_EQ(q.prefault_stack_bytes, 262144u);
  EXPECT_EQ(q.prefault_heap_bytes, 1048576u);
  EXPECT_EQ(q.timer_slack_ns, 1);
  EXPECT_EQ(p.tracking.timer_slack_ns, 0);
}

TEST(RtParams, ErrorsNameTheKey) {
  const auto error_of = [](const std::string& from, const std::string& to) {
    std::string yaml = kYaml;
    const auto at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
    try {
      (void)parse_realtime_params(ConfigNode::from_string(yaml, "test.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("fifo_priority: 80", "fifo_priority: 120").find("control.fifo_priority"),
            std::string::npos);
  EXPECT_NE(error_of("cpu: -1", "cpu: -2").find("tracking.cpu"), std::string::npos);
  EXPECT_NE(error_of("catch_up", "burst").find("overrun_policy"), std::string::npos);
  EXPECT_NE(error_of("prefault_heap: 1048576", "prefault_heap: -1").find("prefault_heap"),
            std::string::npos);
  EXPECT_NE(
      error_of("lock_memory: true", "lock_memory: true\nlock_memroy: true").find("lock_memroy"),
      std::string::npos)
      << "unknown keys are rejected";
}

}  // namespace
}  // namespace dartcatch::runtime
