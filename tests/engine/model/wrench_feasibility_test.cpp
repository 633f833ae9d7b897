// Wrench zonotope and the wrench-feasible workspace requirement (thesis Sect. 3.1.3,
// PARAMETERS.md: every pose within 0.25 m of the centre, |φ| ≤ 30°, produces g + m_EE·a for any
// ‖a‖ ≤ 30 m/s² together with any |M_z| ≤ 30 N·m, with 10 N ≤ τ ≤ 280 N).

#include "model/wrench_feasibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "model/cable_robot.hpp"
#include "support/test_config.hpp"

namespace dartcatch::model {
namespace {

const CableRobot& robot() {
  static const CableRobot r(test::shipped_config().robot);
  return r;
}

Jacobian jacobian_at(const Pose& x) {
  CableVector q;
  Jacobian J;
  EXPECT_EQ(robot().inverse_kinematics(x, q, &J), PoseStatus::kOk) << x.transpose();
  return J;
}

CableVector limits_min() {
  return CableVector::Constant(test::shipped_config().controller.forces.tau_min);
}
CableVector limits_max() {
  return CableVector::Constant(test::shipped_config().controller.forces.tau_max);
}

TEST(WrenchZonotope, SupportEqualsMaximumOverTheSixtyFourCorners) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (int k = 0; k < 300; ++k) {
    const Jacobian J = jacobian_at(Pose(u(rng), u(rng), 2.0 * u(rng)));
    const WrenchZonotope Z(J, limits_min(), limits_max());
    ASSERT_TRUE(Z.full_dimensional());
    const Vec3 n = Vec3(n01(rng), n01(rng), n01(rng)).normalized();
    double best = -std::numeric_limits<double>::infinity();
    for (unsigned corner = 0; corner < 64; ++corner) {
      CableVector tau;
      for (int i = 0; i < kNumCables; ++i)
        tau[i] = (corner >> i) & 1u ? limits_max()[i] : limits_min()[i];
      best = std::max(best, n.dot(-J.transpose() * tau));  // f = −J_ikᵀ τ (Eq. 2.11)
    }
    EXPECT_NEAR(Z.support(n), best, 1e-9 * std::abs(best) + 1e-9);
  }
}

TEST(WrenchZonotope, MarginSeparatesProducibleFromUnproducibleWrenches) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Jacobian J = jacobian_at(Pose(0.1, -0.05, 0.2));
  const WrenchZonotope Z(J, limits_min(), limits_max());
  for (int k = 0; k < 2000; ++k) {
    CableVector tau;
    for (int i = 0; i < kNumCables; ++i) tau[i] = 10.0 + 270.0 * u01(rng);
    EXPECT_GE(Z.margin(-J.transpose() * tau), -1e-9);  // every producible wrench is inside
  }
  for (unsigned corner = 0; corner < 64; ++corner) {  // corners lie inside or on the boundary
    CableVector tau;
    for (int i = 0; i < kNumCables; ++i) tau[i] = (corner >> i) & 1u ? 280.0 : 10.0;
    EXPECT_GE(Z.margin(-J.transpose() * tau), -1e-9);
  }
  // Outside: the certificate normal separates the wrench from every corner.
  const Wrench far(900.0, -400.0, 20.0);
  Vec3 n;
  const double m = Z.margin(far, &n);
  ASSERT_LT(m, 0.0);
  EXPECT_GT(n.dot(far), Z.support(n));
  EXPECT_NEAR(n.dot(far) - Z.support(n), -m, 1e-9);
}

TEST(WrenchZonotope, CylinderScaleIsTight) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    const Jacobian J = jacobian_at(Pose(u(rng), u(rng), 2.0 * u(rng)));
    const WrenchZonotope Z(J, limits_min(), limits_max());
    const WrenchCylinder K{robot().gravity_wrench(), 100.0 + 300.0 * u01(rng), 60.0 * u01(rng)};
    const WrenchSetCheck chk = check_wrench_set(Z, K);
    ASSERT_GT(chk.scale, 0.0);
    EXPECT_EQ(chk.contained, chk.scale >= 1.0);
    // Slightly smaller: every sampled boundary point inside; slightly larger: some point out.
    for (double f : {1.0 - 1e-6, 1.0 + 1e-3}) {
      const double s = chk.scale * f;
      double worst = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 360; ++a) {
        const double th = 2.0 * M_PI * a / 360.0;
        for (double mz : {-1.0, 1.0}) {
          const Wrench w = K.centre + s * Wrench(K.force_radius * std::cos(th),
                                                 K.force_radius * std::sin(th), mz * K.moment_max);
          worst = std::min(worst, Z.margin(w));
        }
      }
      if (f < 1.0)
        EXPECT_GE(worst, -1e-9) << "scale " << chk.scale;
      else
        EXPECT_LT(worst, 0.0) << "scale " << chk.scale;
    }
  }
}

TEST(WrenchFeasibleWorkspace, ShippedGeometryMeetsTheRequirement) {
  const auto& cfg = test::shipped_config();
  const auto& req = cfg.force_distribution.requirement;
  const double m = cfg.robot.ee_mass;
  const WrenchCylinder K{robot().gravity_wrench(), m * req.acceleration, req.moment};
  const double step = 0.01;  // [m] grid step in x_C, y_C
  const int n_phi = 13;      // φ from −phi_max to +phi_max (5° steps for 30°)
  double min_margin = std::numeric_limits<double>::infinity();
  double min_scale = std::numeric_limits<double>::infinity();
  Pose worst = Pose::Zero();
  int poses = 0;
  const int n = static_cast<int>(std::round(req.radius / step));
  for (int ix = -n; ix <= n; ++ix) {
    for (int iy = -n; iy <= n; ++iy) {
      const Vec2 c(ix * step, iy * step);
      if (c.norm() > req.radius + 1e-12) continue;
      for (int ip = 0; ip < n_phi; ++ip) {
        const Pose x(c.x(), c.y(), -req.phi_max + 2.0 * req.phi_max * ip / (n_phi - 1));
        CableVector q;
        Jacobian J;
        ASSERT_EQ(robot().inverse_kinematics(x, q, &J), PoseStatus::kOk) << x.transpose();
        const WrenchZonotope Z(J, CableVector::Constant(cfg.controller.forces.tau_min),
                               CableVector::Constant(cfg.controller.forces.tau_max));
        const WrenchSetCheck chk = check_wrench_set(Z, K);
        ++poses;
        EXPECT_TRUE(chk.contained)
            << "pose " << x.transpose() << " margin " << chk.margin << " scale " << chk.scale;
        if (chk.scale < min_scale) {
          min_scale = chk.scale;
          worst = x;
        }
        min_margin = std::min(min_margin, chk.margin);
      }
    }
  }
  std::printf(
      "wrench-feasible workspace: %d poses (|c| <= %.2f m, |phi| <= %.1f deg), min margin %.2f "
      "(N, N·m), min scale %.3f at x = [%.3f %.3f %.3f]\n",
      poses, req.radius, req.phi_max * 180.0 / M_PI, min_margin, min_scale, worst.x(), worst.y(),
      worst.z());
  EXPECT_GT(poses, 25000);
}

}  // namespace
}  // namespace dartcatch::model
