// Flight prediction accuracy on seeded synthetic throws (issue goal: p95 < 3 mm at 150 ms before
// impact). Prints the table of docs/benchmarks.md ("Flight prediction accuracy"):
//   build/tests/test_tracking --gtest_filter='FlightPredictionAccuracy.*'
// DARTCATCH_ACCURACY_THROWS=<n> overrides the number of throws (default 500; 20 in Debug builds,
// where the sanitizers make each throw ~30× slower).

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "accuracy_harness.hpp"
#include "tracking_test_util.hpp"

namespace dartcatch::tracking {
namespace {

using sim::ThrowGenerator;  // the world generator (engine/sim)

int throw_count() {
  if (const char* env = std::getenv("DARTCATCH_ACCURACY_THROWS"))
    return std::max(1, std::atoi(env));
  return test_util::sweep(500, 20);
}

TEST(FlightPredictionAccuracy, SyntheticThrowsMeetTheGoalAt150msBeforeImpact) {
  const config::Config& c = test::shipped_config();
  const model::DartModel model(c.dart);
  const ThrowGenerator gen(model, c.camera, c.thrower, c.board.surface_z);
  auto tracker = accuracy::make_tracker(c);
  std::vector<accuracy::ThrowResult> results;
  const int n = throw_count();
  for (int i = 0; i < n; ++i)
    results.push_back(accuracy::run_throw(gen, *tracker, 1000u + static_cast<std::uint64_t>(i)));
  const accuracy::Summary s = accuracy::summarise(results);
  std::cout << accuracy::table(s);
  std::vector<accuracy::ThrowResult> worst = results;
  std::sort(worst.begin(), worst.end(), [](const auto& a, const auto& b) {
    return !(a.error[1] <= b.error[1]);  // NaN (no prediction) first
  });
  std::cout << "worst seeds at 150 ms:";
  for (std::size_t i = 0; i < std::min<std::size_t>(5, worst.size()); ++i) {
    std::cout << " " << worst[i].seed << " (" << 1e3 * worst[i].error[1] << " mm)";
  }
  std::cout << "\n";
  // Every throw detected, predicted before 150 ms ahead of impact, and the goal met.
  for (const auto& r : results) {
    EXPECT_FALSE(std::isnan(r.detection_delay)) << "seed " << r.seed << ": throw not detected";
    EXPECT_FALSE(std::isnan(r.error[1]))
        << "seed " << r.seed << ": no valid prediction 150 ms ahead";
  }
  EXPECT_EQ(s.error[1].n, n);
  EXPECT_LT(s.error[1].p95, 3e-3) << "p95 impact error 150 ms before impact";
  // Thesis timeline (Sect. 7.4): detection ≈ 80 ms after release; ours must stay well below the
  // flight time so that the board has time to move.
  EXPECT_LT(s.detection_delay.max, 0.15);
}

}  // namespace
}  // namespace dartcatch::tracking
