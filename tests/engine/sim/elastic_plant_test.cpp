// Full-fidelity plant (issue 5): equilibrium, energy behaviour of the integrator, slack cables,
// the rotational cable mode (thesis Sect. 7.2.2: 60–70 Hz).

#include "sim/elastic_plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::sim {
namespace {

SimParams frictionless(SimParams p) {
  p.friction.static_force = p.friction.coulomb_force = p.friction.viscous = 0.0;
  p.friction.static_torque = p.friction.coulomb_torque = p.friction.viscous_torque = 0.0;
  p.winch.viscous = p.winch.coulomb = 0.0;
  p.cables.damping_time = 0.0;
  p.frame.damping = 0.0;
  return p;
}

TEST(ElasticPlant, StaysAtRestWithTheEquilibriumTorques) {
  const config::Config& cfg = test::shipped_config();
  ElasticPlant plant(cfg.robot, cfg.simulator);
  const Pose home(0.05, -0.02, 0.1);
  plant.reset(home);
  const CableVector T = plant.holding_torques();
  plant.advance(T, 32000);  // 1 s
  EXPECT_LT((plant.state().pose - home).norm(), 1e-6);
  EXPECT_EQ(plant.forces().slack_mask, 0);
  EXPECT_GT(plant.forces().tension.minCoeff(), 0.0);
  // The static forces are those of −J_ikᵀ τ = g around the pretension.
  EXPECT_NEAR(plant.forces().cable_wrench.y(), cfg.robot.ee_mass * cfg.robot.gravity, 1e-3);
}

// Symplectic Euler on the undamped, frictionless plant: the energy error stays bounded (it
// oscillates, it does not drift). Tolerance: 1e-3 of the energy put in by the perturbation over
// 2 s (64,000 steps) that cross the cable modes ≈ 100 times.
TEST(ElasticPlant, FreeUndampedMotionConservesEnergy) {
  const config::Config& cfg = test::shipped_config();
  ElasticPlant plant(cfg.robot, frictionless(cfg.simulator));
  plant.reset(Pose::Zero());
  const CableVector T = plant.holding_torques();
  const double e_rest = plant.energy(T);
  // Kick: EE and frame velocities (a few tens of mJ).
  PlantState s = plant.state();
  (void)s;
  ElasticPlant kicked(cfg.robot, frictionless(cfg.simulator));
  kicked.reset(Pose::Zero());
  // Perturb through torques for 5 ms, then hold the equilibrium torques.
  CableVector push = T;
  push[0] += 0.3;
  push[3] -= 0.2;
  kicked.advance(push, 160);
  const double e0 = kicked.energy(T);
  ASSERT_GT(e0 - e_rest, 1e-3);
  double worst = 0.0;
  for (int k = 0; k < 64000; ++k) {
    kicked.step(T);
    worst = std::max(worst, std::abs(kicked.energy(T) - e0));
  }
  EXPECT_LT(worst, 1e-3 * (e0 - e_rest)) << "perturbation energy " << (e0 - e_rest) << " J";
  RecordProperty("relative_energy_error", std::to_string(worst / (e0 - e_rest)));
}

TEST(ElasticPlant, ACableWithoutTorqueGoesSlackAndCarriesNothing) {
  const config::Config& cfg = test::shipped_config();
  ElasticPlant plant(cfg.robot, cfg.simulator);
  plant.reset(Pose::Zero());
  CableVector T = plant.holding_torques();
  T[2] = 0.0;  // drive 3 lets go: its winch pays out cable
  bool slack_seen = false;
  for (int k = 0; k < 3200; ++k) {
    plant.step(T);
    EXPECT_GE(plant.forces().tension.minCoeff(), 0.0);
    if (plant.forces().slack_mask & (1u << 2)) {
      slack_seen = true;
      EXPECT_EQ(plant.forces().tension[2], 0.0);
    }
  }
  EXPECT_TRUE(slack_seen);
}

// The thesis (Sect. 7.2.2) sees 60–70 Hz in the rotation error and reads it as "the elastic
// cables, which form a vibratory system with the inertia of the EE": the EE on its cables with
// the winches held, K = J_ikᵀ diag(EA/u) J_ik against M_EE, linearised about home. (With the
// winches free the same mode rises to ≈ 150 Hz.)
TEST(ElasticPlant, RotationalCableModeLiesNear60To70Hz) {
  const config::Config& cfg = test::shipped_config();
  ElasticPlant plant(cfg.robot, cfg.simulator);
  plant.reset(Pose::Zero());
  CableVector l;
  Jacobian J;
  ASSERT_EQ(plant.robot().inverse_kinematics(Pose::Zero(), l, &J), model::PoseStatus::kOk);
  const CableVector k =
      cfg.simulator.cables.axial_stiffness * plant.unstretched_lengths().cwiseInverse();
  const Matrix3 K = J.transpose() * k.asDiagonal() * J;
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix3> es(K, plant.robot().ee_mass_matrix());
  int best = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(es.eigenvectors()(2, i)) > std::abs(es.eigenvectors()(2, best))) best = i;
  }
  const double f = std::sqrt(es.eigenvalues()[best]) / (2 * std::numbers::pi);
  RecordProperty("rotational_mode_hz", std::to_string(f));
  EXPECT_GT(f, 60.0);
  EXPECT_LT(f, 70.0);
}

TEST(ElasticPlant, StepAllocatesNothing) {
  const config::Config& cfg = test::shipped_config();
  ElasticPlant plant(cfg.robot, cfg.simulator);
  plant.reset(Pose::Zero());
  const CableVector T = plant.holding_torques();
  test::AllocationScope scope;
  plant.advance(T, 100);
  EXPECT_EQ(scope.count(), 0u);
}

TEST(ElasticPlant, RefusesNonPhysicalParameters) {
  const config::Config& cfg = test::shipped_config();
  SimParams p = cfg.simulator;
  p.cables.axial_stiffness = 0.0;
  EXPECT_THROW(ElasticPlant(cfg.robot, p), std::invalid_argument);
  model::RobotParams r = cfg.robot;
  r.ee_mass = -1.0;
  EXPECT_THROW(ElasticPlant(r, cfg.simulator), std::invalid_argument);
}

}  // namespace
}  // namespace dartcatch::sim
