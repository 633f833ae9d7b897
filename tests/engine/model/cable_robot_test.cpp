// Inverse kinematics, Jacobian and its derivative (thesis Eq. 2.3–2.9) and dynamics (Eq. 2.17).

#include "model/cable_robot.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "support/test_config.hpp"

namespace dartcatch::model {
namespace {

const CableRobot& robot() {
  static const CableRobot r(test::shipped_config().robot);
  return r;
}

Pose random_pose(std::mt19937& rng, double radius = 0.25, double phi = 0.5) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec2 c;
  do c = Vec2(u(rng), u(rng)) * radius;
  while (c.norm() > radius);
  return Pose(c.x(), c.y(), u(rng) * phi);
}

double relative_error(const Jacobian& a, const Jacobian& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-12);
}

TEST(CableRobot, HomePoseHasEqualPlanarGeometryAndWoundCables) {
  CableVector q;
  Jacobian J;
  ASSERT_EQ(robot().inverse_kinematics(Pose::Zero(), q, &J), PoseStatus::kOk);
  const RobotParams& p = robot().params();
  for (int i = 0; i < kNumCables; ++i) {
    const CableParams& c = p.cables[static_cast<std::size_t>(i)];
    const double dz = c.anchor_z - c.groove_z;
    const double free = std::sqrt(c.anchor.squaredNorm() - p.disk_radius * p.disk_radius + dz * dz);
    // Eq. 2.6 at home: l = |r_AB| + r·w_home + l_s.
    EXPECT_NEAR(q[i], free + p.disk_radius * p.wrap_at_home + p.spare_length, 1e-12);
    // ∂l/∂φ = −s·r (Eq. 2.4)
    EXPECT_DOUBLE_EQ(J(i, 2), -c.wrap * p.disk_radius);
    // In the plane the translational row is minus the unit cable direction (|·| = 1 for Δz = 0,
    // slightly less with the z offset).
    const double n = J.row(i).head<2>().norm();
    EXPECT_LE(n, 1.0 + 1e-12);
    EXPECT_GT(n, 0.9999);
  }
}

TEST(CableRobot, RotatingTheDiskWindsAndUnwindsByRTimesAngle) {
  CableVector q0, q1;
  ASSERT_EQ(robot().inverse_kinematics(Pose::Zero(), q0), PoseStatus::kOk);
  ASSERT_EQ(robot().inverse_kinematics(Pose(0, 0, 0.3), q1), PoseStatus::kOk);
  const RobotParams& p = robot().params();
  for (int i = 0; i < kNumCables; ++i) {
    EXPECT_NEAR(q1[i] - q0[i], -p.cables[static_cast<std::size_t>(i)].wrap * p.disk_radius * 0.3,
                1e-12);
  }
}

TEST(CableRobot, JacobianMatchesCentralFiniteDifferences) {
  std::mt19937 rng(42);
  const double h = 1e-6;
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const Pose x = random_pose(rng, 0.3, 1.5);
    CableVector q;
    Jacobian J;
    ASSERT_EQ(robot().inverse_kinematics(x, q, &J), PoseStatus::kOk) << x.transpose();
    Jacobian fd;
    for (int k = 0; k < kPoseDim; ++k) {
      CableVector qp, qm;
      Pose xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      ASSERT_EQ(robot().inverse_kinematics(xp, qp), PoseStatus::kOk);
      ASSERT_EQ(robot().inverse_kinematics(xm, qm), PoseStatus::kOk);
      fd.col(k) = (qp - qm) / (2 * h);
    }
    const double err = relative_error(J, fd);
    worst = std::max(worst, err);
    ASSERT_LT(err, 1e-6) << "pose " << x.transpose();
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(CableRobot, JacobianDerivativeMatchesFiniteDifferencesAlongMotion) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-6;
  for (int n = 0; n < 2000; ++n) {
    const Pose x = random_pose(rng, 0.3, 1.5);
    const Pose xd(2.5 * u(rng), 2.5 * u(rng), 12.0 * u(rng));
    Jacobian J_dot, Jp, Jm;
    CableVector q;
    ASSERT_TRUE(robot().jacobian_derivative(x, xd, J_dot));
    ASSERT_EQ(robot().inverse_kinematics(x + h * xd, q, &Jp), PoseStatus::kOk);
    ASSERT_EQ(robot().inverse_kinematics(x - h * xd, q, &Jm), PoseStatus::kOk);
    const Jacobian fd = (Jp - Jm) / (2 * h);
    ASSERT_LT(relative_error(J_dot, fd), 1e-6)
        << "pose " << x.transpose() << " vel " << xd.transpose();
  }
}

TEST(CableRobot, InfeasiblePosesAreReportedNotComputedIntoNaN) {
  const RobotParams& p = robot().params();
  CableVector q = CableVector::Constant(-1.0);
  const CableVector before = q;
  // Centre the disk on an anchor: the anchor lies inside the disk.
  const Vec2 a = p.cables[0].anchor;
  EXPECT_EQ(robot().inverse_kinematics(Pose(a.x(), a.y(), 0.0), q), PoseStatus::kAnchorInsideDisk);
  EXPECT_EQ(q, before);
  // Rotate far enough that cables wound the other way run out of wound length.
  EXPECT_EQ(robot().inverse_kinematics(Pose(0, 0, p.wrap_at_home + 0.1), q),
            PoseStatus::kCableUnwound);
  EXPECT_EQ(robot().inverse_kinematics(Pose(std::nan(""), 0, 0), q), PoseStatus::kNotFinite);
  EXPECT_EQ(q, before);
  EXPECT_EQ(robot().check_pose(Pose(p.workspace_radius + 0.01, 0, 0)),
            PoseStatus::kOutsideWorkspace);
  EXPECT_EQ(robot().check_pose(Pose(0, 0, p.workspace_phi + 0.01)), PoseStatus::kOutsideWorkspace);
  EXPECT_EQ(robot().check_pose(Pose(0.1, -0.1, 0.2)), PoseStatus::kOk);
  Jacobian Jd;
  EXPECT_FALSE(robot().jacobian_derivative(Pose(a.x(), a.y(), 0.0), Pose::Zero(), Jd));
}

TEST(CableRobot, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(3);
  for (int n = 0; n < 500; ++n) {
    CableVector q;
    Jacobian J;
    ASSERT_EQ(robot().inverse_kinematics(random_pose(rng), q, &J), PoseStatus::kOk);
    const Matrix3 M = robot().mass_matrix(J);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12);
    Eigen::SelfAdjointEigenSolver<Matrix3> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), robot().params().ee_inertia * 0.99);
  }
}

// Eq. 2.17 is derived from Eq. 2.12–2.14; check that forward_dynamics satisfies each of them.
TEST(CableRobot, ForwardDynamicsSatisfiesTheSubsystemBalances) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const RobotParams& p = robot().params();
  for (int n = 0; n < 500; ++n) {
    const Pose x = random_pose(rng);
    const Pose xd(u(rng), u(rng), 5 * u(rng));
    CableVector T;
    for (int i = 0; i < kNumCables; ++i) T[i] = -1.0 + 0.5 * u(rng);
    Pose xdd;
    CableVector tau;
    ASSERT_EQ(robot().forward_dynamics(x, xd, T, xdd, &tau), PoseStatus::kOk);
    CableVector q;
    Jacobian J, J_dot;
    ASSERT_EQ(robot().inverse_kinematics(x, q, &J), PoseStatus::kOk);
    ASSERT_TRUE(robot().jacobian_derivative(x, xd, J_dot));
    // EE balance, Eq. 2.14: M_EE ẍ = −J_ikᵀ τ − g
    const Pose ee = robot().ee_mass_matrix() * xdd + J.transpose() * tau + robot().gravity_wrench();
    EXPECT_LT(ee.norm(), 1e-9);
    // Winch balance, Eq. 2.13 with Eq. 2.12: I_w q̈/ν = T + ν τ
    const CableVector qdd = J * xdd + J_dot * xd;
    const CableVector w = p.winch_inertia * qdd / p.winch_ratio - T - p.winch_ratio * tau;
    EXPECT_LT(w.norm(), 1e-9);
  }
}

}  // namespace
}  // namespace dartcatch::model
