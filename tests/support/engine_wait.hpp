#pragma once
// Tests of the clock-paced engines (real threads): wait for a snapshot condition with a generous
// timeout, so that pass/fail depends on the outcome, never on timing jitter.

#include <chrono>
#include <thread>

#include "runtime/engine_api.hpp"

namespace dartcatch::test {

/// Polls `engine.snapshot()` every 10 ms until `pred` holds or `seconds` have passed; returns
/// whether it held.
template <class Pred>
bool wait_for(const runtime::Engine& engine, Pred pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (pred(engine.snapshot())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred(engine.snapshot());
}

}  // namespace dartcatch::test
