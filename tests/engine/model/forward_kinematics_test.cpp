// Forward kinematics as nonlinear least squares (thesis Eq. 2.8).

#include "model/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::model {
namespace {

const CableRobot& robot() {
  static const CableRobot r(test::shipped_config().robot);
  return r;
}

constexpr double kDeg = std::numbers::pi / 180.0;

Pose random_pose(std::mt19937& rng, double radius, double phi) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec2 c;
  do c = Vec2(u(rng), u(rng)) * radius;
  while (c.norm() > radius);
  return Pose(c.x(), c.y(), u(rng) * phi);
}

TEST(ForwardKinematics, WarmStartConvergesWithinAFewIterations) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int worst = 0;
  for (int n = 0; n < 2000; ++n) {
    const Pose x_true = random_pose(rng, 0.3, 30 * kDeg);
    CableVector q;
    ASSERT_EQ(robot().inverse_kinematics(x_true, q), PoseStatus::kOk);
    // Previous cycle's pose: at 2.5 m/s and 12 rad/s one 125 µs cycle is 0.3 mm and 1.5 mrad.
    Pose x = x_true + Pose(0.3e-3 * u(rng), 0.3e-3 * u(rng), 1.5e-3 * u(rng));
    const FkResult r = forward_kinematics(robot(), q, x);
    ASSERT_EQ(r.status, FkStatus::kConverged) << x_true.transpose();
    EXPECT_LT((x - x_true).norm(), 1e-9);
    worst = std::max(worst, r.iterations);
  }
  EXPECT_LE(worst, 4);
}

// 0.1 mm of noise on every cable length, bounded (uniform in ±0.1 mm): the pose is recovered to
// 0.2 mm and 1 mrad everywhere in the workspace (|c| ≤ 0.3 m, |φ| ≤ 30°).
TEST(ForwardKinematics, NoisyLengthsGiveThePoseToFractionsOfAMillimetre) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> noise(-1e-4, 1e-4);
  double worst_pos = 0.0, worst_phi = 0.0;
  for (int n = 0; n < 5000; ++n) {
    const Pose x_true = random_pose(rng, 0.3, 30 * kDeg);
    CableVector q;
    ASSERT_EQ(robot().inverse_kinematics(x_true, q), PoseStatus::kOk);
    for (int i = 0; i < kNumCables; ++i) q[i] += noise(rng);
    Pose x = x_true;
    ASSERT_NE(forward_kinematics(robot(), q, x).status, FkStatus::kInfeasible);
    worst_pos = std::max(worst_pos, (x - x_true).head<2>().norm());
    worst_phi = std::max(worst_phi, std::abs(x.z() - x_true.z()));
  }
  EXPECT_LT(worst_pos, 0.2e-3);
  EXPECT_LT(worst_phi, 1e-3);
  RecordProperty("worst_position_error_m", std::to_string(worst_pos));
  RecordProperty("worst_angle_error_rad", std::to_string(worst_phi));
}

TEST(ForwardKinematics, ColdStartFromTheCentreConvergesWithin30cm) {
  std::mt19937 rng(3);
  for (int n = 0; n < 2000; ++n) {
    const Pose x_true = random_pose(rng, 0.3, 30 * kDeg);
    CableVector q;
    ASSERT_EQ(robot().inverse_kinematics(x_true, q), PoseStatus::kOk);
    Pose x = Pose::Zero();
    const FkResult r = forward_kinematics(robot(), q, x);
    ASSERT_EQ(r.status, FkStatus::kConverged) << x_true.transpose();
    ASSERT_LT((x - x_true).norm(), 1e-9) << x_true.transpose();
  }
}

TEST(ForwardKinematics, BadLengthsAreReportedNotNaN) {
  CableVector q = CableVector::Constant(1.0);
  q[2] = std::nan("");
  Pose x = Pose::Zero();
  EXPECT_EQ(forward_kinematics(robot(), q, x).status, FkStatus::kInfeasible);
  EXPECT_TRUE(x.allFinite());
}

TEST(ForwardKinematics, AllocatesNothing) {
  CableVector q;
  ASSERT_EQ(robot().inverse_kinematics(Pose(0.1, 0.05, 0.2), q), PoseStatus::kOk);
  Pose x = Pose::Zero();
  test::AllocationScope scope;
  const FkResult r = forward_kinematics(robot(), q, x);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(r.status, FkStatus::kConverged);
}

}  // namespace
}  // namespace dartcatch::model
