#pragma once
// Tests of the clock-paced engines (real threads): wait for a snapshot condition with a generous
// timeout, so that pass/fail depends on the outcome, never on timing jitter.

#include <chrono>
#include <thread>

#include "runtime/engine_api.hpp"

namespace dartcatch::test {

/// `cfg` made fit for real-thread engines on a shared, loaded 2-core test machine: no memory
/// locking or SCHED_FIFO, the overrun watchdog effectively off — a cycle can miss its 125 µs
/// deadline when other builds run (or under sanitizers) — an operator heartbeat timeout of 5 s,
/// and a camera watchdog of 1 s instead of 0.1 s (the tracking thread was once starved for longer
/// than 0.1 s while armed: "camera stream silent"). A fault from either would fail a test for a
/// reason it does not test; the watchdogs have their own tests
/// (CatchSupervisor.ConsecutiveOverrunsRaiseAFault, CatchLoop.SilentCamerasWhileArmedRaiseAFault).
inline config::Config for_shared_machine(config::Config cfg) {
  cfg.realtime.lock_memory = false;
  cfg.realtime.control.fifo_priority = 0;
  cfg.realtime.tracking.fifo_priority = 0;
  cfg.runtime.watchdog.max_consecutive_overruns = 10000;
  cfg.runtime.watchdog.camera_timeout = 1.0;
  cfg.runtime.watchdog.operator_timeout = 5.0;  // a test thread descheduled for > 0.5 s
  return cfg;
}

/// Polls `engine.snapshot()` every 10 ms until `pred` holds or `seconds` have passed, sending
/// the operator's heartbeat meanwhile (the test is the front end); returns whether it held.
template <class Pred>
bool wait_for(runtime::Engine& engine, Pred pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    engine.heartbeat();
    if (pred(engine.snapshot())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred(engine.snapshot());
}

}  // namespace dartcatch::test
