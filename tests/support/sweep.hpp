#pragma once
// Test sizes that depend on the build: a sweep of synthetic throws costs ~30× more in Debug and
// sanitizer builds (CI runs both).

namespace dartcatch::test {

/// `release` in optimised builds, `debug` in Debug/sanitizer builds.
constexpr int sweep(int release, int debug) {
#ifdef NDEBUG
  (void)debug;
  return release;
#else
  (void)release;
  return debug;
#endif
}

}  // namespace dartcatch::test
