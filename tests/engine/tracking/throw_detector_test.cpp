// Throw detection state machine (Sect. 6.4, thresholds of Sect. 7.4).

#include "tracking/throw_detector.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "support/test_config.hpp"

namespace dartcatch::tracking {
namespace {

const ThrowDetectorParams& params() { return test::shipped_config().observer.throw_detection; }

// Drives a detector along z(t) = z0 + v t (straight towards the board for v < 0) at 360 Hz and
// returns the z at which each event happened (NaN if never).
struct Trace {
  double armed = std::numeric_limits<double>::quiet_NaN();
  double detected = std::numeric_limits<double>::quiet_NaN();
  double valid = std::numeric_limits<double>::quiet_NaN();
  double impact = std::numeric_limits<double>::quiet_NaN();
};

Trace run(double z0, double v, double duration, double board_z = 0.0, double l_t = 0.03) {
  ThrowDetector d(params());
  Trace tr;
  for (double t = 0.0; t <= duration; t += 1.0 / 360.0) {
    const Vec3 p(0.0, 0.0, z0 + v * t);
    switch (d.step(p, Vec3(0.0, 0.0, v), p.z() - l_t - board_z)) {
      case ThrowEvent::kArmed:
        tr.armed = p.z();
        break;
      case ThrowEvent::kThrowDetected:
        tr.detected = p.z();
        break;
      case ThrowEvent::kPredictionValid:
        tr.valid = p.z();
        break;
      case ThrowEvent::kImpact:
        tr.impact = p.z();
        break;
      case ThrowEvent::kNone:
        break;
    }
  }
  return tr;
}

TEST(ThrowDetector, ThrowTowardsTheBoardGoesThroughEveryStateInOrder) {
  const Trace tr = run(2.3, -5.5, 0.5);
  EXPECT_GT(tr.armed, params().arm_z);
  // Sect. 7.4: airborne at the first frame below 1.8 m.
  EXPECT_LT(tr.detected, params().airborne_z);
  EXPECT_GT(tr.detected, params().airborne_z - 5.5 / 360.0 - 1e-12);
  // Valid once 0.1 m travelled and below 1.7 m.
  EXPECT_LE(tr.valid, std::min(params().valid_z, tr.detected - params().valid_travel) + 1e-12);
  EXPECT_GT(tr.valid,
            std::min(params().valid_z, tr.detected - params().valid_travel) - 5.5 / 360.0);
  EXPECT_LE(tr.impact, 0.03 + params().impact_margin + 1e-12);
}

TEST(ThrowDetector, DartInTheBoardOrHeldStillOrMovedSlowlyIsNoThrow) {
  const Trace board = run(0.03, 0.0, 1.0);  // stuck in the board: below 1.8 m but never armed
  EXPECT_TRUE(std::isnan(board.armed));
  EXPECT_TRUE(std::isnan(board.detected));
  const Trace held = run(2.2, 0.0, 1.0);  // in the hand: armed, never thrown
  EXPECT_FALSE(std::isnan(held.armed));
  EXPECT_TRUE(std::isnan(held.detected));
  // Carried towards the board at walking pace (below min_speed): no throw.
  const Trace walk = run(2.2, -0.5 * params().min_speed, 1.5);
  EXPECT_FALSE(std::isnan(walk.armed));
  EXPECT_TRUE(std::isnan(walk.detected));
  // Thrown away from the board: no throw.
  const Trace away = run(2.2, +5.0, 0.5);
  EXPECT_TRUE(std::isnan(away.detected));
}

TEST(ThrowDetector, NonFiniteInputIsIgnored) {
  ThrowDetector d(params());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(d.step(Vec3(0, 0, nan), Vec3::Zero(), 1.0), ThrowEvent::kNone);
  EXPECT_EQ(d.state(), ThrowState::kHandHeld);
  EXPECT_EQ(d.step(Vec3(0, 0, 2.2), Vec3::Zero(), 2.0), ThrowEvent::kArmed);
  EXPECT_EQ(d.step(Vec3(0, 0, 1.7), Vec3(0, 0, nan), 1.6), ThrowEvent::kNone);
  EXPECT_EQ(d.state(), ThrowState::kArmed);
}

}  // namespace
}  // namespace dartcatch::tracking
