// The embedded simulator behind the Engine interface, paced by the clock (real threads): what
// the operator application relies on. Pass/fail never depends on timing jitter: waits are
// generous and only the outcome is checked.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "runtime/engine_api.hpp"
#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

const model::TargetArea kT20{model::Ring::kTriple, 20};

template <class Pred>
bool wait_for(const Engine& e, Pred pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (pred(e.snapshot())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred(e.snapshot());
}

/// The shipped configuration for a test on a shared machine: no memory locking or SCHED_FIFO,
/// and no overrun watchdog (under sanitizers a cycle can take longer than 125 µs; the watchdog
/// itself is tested in CatchSupervisor.ConsecutiveOverrunsRaiseAFault).
io::Config test_config() {
  io::Config cfg = test::shipped_config();
  cfg.realtime.lock_memory = false;
  cfg.realtime.control.fifo_priority = 0;
  cfg.realtime.tracking.fifo_priority = 0;
  cfg.runtime.watchdog.max_consecutive_overruns = 10000;
  return cfg;
}

SimulatedEngineOptions quiet_options() {
  SimulatedEngineOptions o;
  o.seed = 5;
  return o;
}

TEST(SimulatedEngine, ArmThrowAndCatch) {
  auto e = make_simulated_engine(test_config(), quiet_options());
  e->start();
  ASSERT_TRUE(wait_for(*e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0))
      << to_string(e->snapshot().state) << " " << e->snapshot().reason.data();
  EXPECT_FALSE(e->throw_now().kind == CommandResult::Kind::kRefused);  // ready: a throw anyway
  ASSERT_TRUE(wait_for(*e, [](const Snapshot& s) { return s.throws == 1; }, 60.0));
  EXPECT_TRUE(e->arm(kT20).ok());
  EXPECT_TRUE(wait_for(*e, [](const Snapshot& s) { return s.state == CatchState::kArmed; }, 3.0));
  // The dart of the first throw is pulled 1 s (simulated) after it landed; then the next throw.
  ASSERT_TRUE(wait_for(*e, [](const Snapshot& s) { return !s.true_dart_visible; }, 30.0));
  const CommandResult thrown = e->throw_now();
  EXPECT_TRUE(thrown.ok()) << thrown.message;
  ASSERT_TRUE(wait_for(*e, [](const Snapshot& s) { return s.throws == 2; }, 60.0));
  const Snapshot s = e->snapshot();
  EXPECT_EQ(s.last_throw.target, kT20);
  EXPECT_TRUE(s.last_throw.area == kT20) << model::to_string(s.last_throw.area) << " miss "
                                         << s.last_throw.miss_distance * 1e3 << " mm";
  EXPECT_GT(s.control_rate, 1000.0);
  EXPECT_GT(s.camera_rate, 100.0);
  TelemetrySample buf[512];
  EXPECT_GT(e->drain_telemetry(buf), 0u);
  e->stop();
}

TEST(SimulatedEngine, TuningIsValidatedAndWaitsForASafeState) {
  auto e = make_simulated_engine(test_config(), quiet_options());
  e->start();
  ASSERT_TRUE(wait_for(*e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  io::Config bad = e->config();
  bad.motion.limits.v_max = -1.0;
  const CommandResult r = e->apply_tuning(bad);
  EXPECT_EQ(r.kind, CommandResult::Kind::kRefused);
  EXPECT_NE(r.message.find("v_max"), std::string::npos) << r.message;
  io::Config slower = e->config();
  slower.motion.limits.v_max = 1.5;
  EXPECT_EQ(e->apply_tuning(slower).kind, CommandResult::Kind::kAccepted);
  EXPECT_EQ(e->config().motion.limits.v_max, 1.5);
  ASSERT_TRUE(e->arm(kT20).ok());
  slower.motion.limits.v_max = 1.2;
  EXPECT_EQ(e->apply_tuning(slower).kind, CommandResult::Kind::kQueued);
  EXPECT_TRUE(wait_for(*e, [](const Snapshot& s) { return s.params_pending; }, 1.0));
  ASSERT_TRUE(e->disarm().ok());
  EXPECT_TRUE(wait_for(*e, [](const Snapshot& s) { return !s.params_pending; }, 3.0));
  EXPECT_EQ(e->config().motion.limits.v_max, 1.2);
  EXPECT_EQ(e->set_profile("nobody").kind, CommandResult::Kind::kRefused);
  EXPECT_TRUE(e->set_profile("fast").ok());
  EXPECT_TRUE(e->emergency_stop().ok());
  EXPECT_TRUE(wait_for(*e, [](const Snapshot& s) { return s.fault == FaultReason::kEmergencyStop; }, 2.0));
  e->stop();
}

}  // namespace
}  // namespace dartcatch::runtime
