// EKF of thesis Sect. 6.4 (Eq. 6.23–6.39): convergence, the equivalence of the sequential and the
// batch update, covariance health and degenerate input.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "support/test_config.hpp"
#include "tracking/dart_observer.hpp"
#include "tracking_test_util.hpp"

namespace dartcatch::tracking {
namespace {

using model::DartState;
using test_util::dart_model;
using test_util::dart_state;

const EkfParams& ekf_params() { return test::shipped_config().observer.ekf; }

AssignedMarkers measure(const DartState& z, std::mt19937& rng, double sigma_x, double sigma_yz,
                        int drop_slot = -1) {
  std::normal_distribution<double> n(0.0, 1.0);
  const MarkerVector y = dart_model().markers(z);
  AssignedMarkers m;
  for (int s = 0; s < 3; ++s) {
    if (s == drop_slot) continue;
    const auto su = static_cast<std::size_t>(s);
    m.index[su] = s;
    m.position[su] =
        Vec3(y.segment<3>(3 * s)) + Vec3(sigma_x * n(rng), sigma_yz * n(rng), sigma_yz * n(rng));
    m.residual[su] = 3e-4;
  }
  return m;
}

DartState rk4(const DartState& z, double h) {
  const auto& m = dart_model();
  const auto u = FlightStage::kAirborne;
  const DartState k1 = m.derivative(z, u), k2 = m.derivative(z + 0.5 * h * k1, u);
  const DartState k3 = m.derivative(z + 0.5 * h * k2, u), k4 = m.derivative(z + h * k3, u);
  return z + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

/// Smallest eigenvalue of the correlation matrix D^-½ P D^-½: scale-free, so that a P with
/// variances from 10⁸ (just reset) down to 10⁻⁹ m² (measured position) can be judged.
double min_eigenvalue(const StateCovariance& P) {
  if ((P.diagonal().array() <= 0.0).any()) return -1.0;
  const DartState d = P.diagonal().cwiseSqrt().cwiseInverse();
  const StateCovariance corr = d.asDiagonal() * P * d.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<StateCovariance>(corr).eigenvalues().minCoeff();
}

TEST(DartObserver, TracksAnAirborneDartAfterTheResetOfEq639) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> jitter(-2e-4, 2e-4);
  DartObserver obs(ekf_params(), dart_model());
  DartState truth = dart_state(Vec3(0.02, 0.05, 1.95), 0.40, -0.02, Vec3(0.1, 1.9, -5.2));
  truth[model::kOmega1] = -6.0;
  double t = 10.0;
  obs.initialise(measure(truth, rng, 5e-4, 2e-4), t);
  obs.switch_to_airborne();
  EXPECT_EQ(obs.covariance(), ekf_params().p_airborne * StateCovariance::Identity());
  for (int j = 1; j <= 90; ++j) {
    const double dt = 1.0 / 360.0 + jitter(rng);
    for (int k = 0; k < 10; ++k) truth = rk4(truth, dt / 10);
    t += dt;
    ASSERT_EQ(obs.predict(t), ObserverStatus::kOk);
    ASSERT_EQ(obs.update(measure(truth, rng, 5e-4, 2e-4, j % 11 == 0 ? j % 3 : -1)),
              ObserverStatus::kOk);
    const StateCovariance& P = obs.covariance();
    ASSERT_EQ((P - P.transpose()).norm(), 0.0) << "frame " << j;
    ASSERT_GT(min_eigenvalue(P), 0.0) << "frame " << j;
  }
  const DartState e = obs.state() - truth;
  EXPECT_LT(e.head<3>().norm(), 5e-4) << e.transpose();
  EXPECT_LT(e.segment<3>(3).norm(), 0.03) << e.transpose();
  EXPECT_LT(std::abs(e[model::kPitch]) + std::abs(e[model::kYaw]), 0.01) << e.transpose();
  EXPECT_LT(std::abs(e[model::kOmega1]) + std::abs(e[model::kOmega2]), 1.0) << e.transpose();
}

TEST(DartObserver, AnUpdateThatContradictsTheCovarianceIsRejectedAndCounted) {
  std::mt19937 rng(23);
  DartObserver obs(ekf_params(), dart_model());
  DartState truth = dart_state(Vec3(0.0, 0.0, 1.9), 0.35, 0.0, Vec3(0.0, 1.8, -6.0));
  double t = 5.0;
  obs.initialise(measure(truth, rng, 5e-4, 2e-4), t);
  obs.switch_to_airborne();
  double worst_nis = 0.0;
  for (int j = 1; j <= 40; ++j) {  // consistent frames: accepted, NIS of the order of 9
    for (int k = 0; k < 10; ++k) truth = rk4(truth, 1.0 / 3600.0);
    t += 1.0 / 360.0;
    ASSERT_EQ(obs.predict(t), ObserverStatus::kOk);
    ASSERT_EQ(obs.update(measure(truth, rng, 5e-4, 2e-4)), ObserverStatus::kOk) << "frame " << j;
    if (j > 5) worst_nis = std::max(worst_nis, obs.last_nis());
  }
  EXPECT_LT(worst_nis, ekf_params().max_nis);
  // The markers 1 cm off in x (within the 2 cm assignment and 5 cm innovation gates, 20 σ).
  for (int k = 0; k < 10; ++k) truth = rk4(truth, 1.0 / 3600.0);
  t += 1.0 / 360.0;
  ASSERT_EQ(obs.predict(t), ObserverStatus::kOk);
  const DartState prior = obs.state();
  const StateCovariance P_prior = obs.covariance();
  AssignedMarkers off = measure(truth, rng, 5e-4, 2e-4);
  for (Vec3& r : off.position) r.x() += 0.01;
  EXPECT_EQ(obs.update(off), ObserverStatus::kRejected);
  EXPECT_GT(obs.last_nis(), ekf_params().max_nis);
  EXPECT_EQ(obs.rejected_updates(), 1);
  EXPECT_EQ(obs.state(), prior);  // ẑ⁻ and P⁻ kept
  EXPECT_EQ(obs.covariance(), P_prior);
  // Without the gate the same update is taken.
  EkfParams p = ekf_params();
  p.max_nis = 0.0;
  DartObserver ungated(p, dart_model());
  ungated.initialise(measure(truth, rng, 0.0, 0.0), t);
  ASSERT_EQ(ungated.predict(t), ObserverStatus::kOk);
  EXPECT_EQ(ungated.update(off), ObserverStatus::kOk);
}

TEST(DartObserver, SquareRootFormKeepsPPositiveAtTheConditionOfEq639) {
  // P = 10⁸·I against marker variances of 2·10⁻⁸ m²: the covariance form of Eq. 6.38 must
  // cancel 16 digits and came out indefinite on simulated throw 773 (closed_loop_throw_test.cpp
  // is the test that failed before the fix). Here: over seeded airborne starts, S Sᵀ is the
  // reported P and P stays positive definite (scale-free check). 50 starts (10 in Debug).
  std::mt19937 rng(24);
  for (int trial = 0; trial < test_util::sweep(50, 10); ++trial) {
    DartObserver obs(ekf_params(), dart_model());
    std::normal_distribution<double> n(0.0, 1.0);
    DartState truth = dart_state(Vec3(0.05 * n(rng), 0.05 * n(rng), 1.85), 0.3 + 0.05 * n(rng),
                                 0.05 * n(rng), Vec3(0.2 * n(rng), 1.7, -6.0));
    double t = 1.0;
    obs.initialise(measure(truth, rng, 5e-4, 2e-4), t);
    obs.switch_to_airborne();
    for (int j = 1; j <= 30; ++j) {
      for (int k = 0; k < 10; ++k) truth = rk4(truth, 1.0 / 3600.0);
      t += 1.0 / 360.0;
      ASSERT_EQ(obs.predict(t), ObserverStatus::kOk);
      ASSERT_EQ(obs.update(measure(truth, rng, 5e-4, 2e-4, j % 7 == 0 ? j % 3 : -1)),
                ObserverStatus::kOk)
          << "trial " << trial << " frame " << j;
      ASSERT_GT(min_eigenvalue(obs.covariance()), 0.0) << "trial " << trial << " frame " << j;
      const StateCovariance& S = obs.covariance_factor();
      ASSERT_LT((S * S.transpose() - obs.covariance()).norm(), 1e-12 * obs.covariance().norm());
    }
    EXPECT_LT((obs.state() - truth).head<3>().norm(), 1e-3) << "trial " << trial;
  }
}

TEST(DartObserver, SequentialUpdateEqualsTheBatchUpdateOfEq636to638) {
  std::mt19937 rng(22);
  std::normal_distribution<double> n(0.0, 1.0);
  EkfParams p = ekf_params();
  p.complete_after_reset = 0;  // partial sets right after initialisation, for the comparison
  for (int trial = 0; trial < 200; ++trial) {
    DartObserver obs(p, dart_model());
    const DartState truth = dart_state(Vec3(0.1 * n(rng), 0.1 * n(rng), 1.5 + 0.2 * n(rng)),
                                       0.3 * n(rng), 0.3 * n(rng), Vec3(n(rng), n(rng), -5.0));
    AssignedMarkers init = measure(truth, rng, 0.0, 0.0);
    obs.initialise(init, 0.0);
    ASSERT_EQ(obs.predict(0.0), ObserverStatus::kOk);  // Δt = 0: only ŷ
    // A moderate, well-conditioned prior so that the batch formula is accurate.
    const DartState prior = obs.state();
    const int drop = trial % 4 - 1;  // −1: none
    const AssignedMarkers m = measure(truth, rng, 2e-3, 2e-3, drop);
    // Batch: K = P Cᵀ (C P Cᵀ + R)⁻¹ with the rows of the missing marker given ρ = 10⁹ m.
    StateCovariance P0 = 1e-3 * StateCovariance::Identity();
    const model::OutputJacobian C = dart_model().markers_jacobian(prior);
    Eigen::Matrix<double, 9, 9> R = Eigen::Matrix<double, 9, 9>::Zero();
    MarkerVector y = obs.predicted_markers();
    for (int s = 0; s < 3; ++s) {
      const bool present = m.present(s);
      const double rho = present ? m.residual[static_cast<std::size_t>(s)] : p.missing_residual;
      for (int a = 0; a < 3; ++a) R(3 * s + a, 3 * s + a) = p.r_mk * rho * p.axis_scale[a];
      if (present) y.segment<3>(3 * s) = m.position[static_cast<std::size_t>(s)];
    }
    const Eigen::Matrix<double, 9, 9> S = C * P0 * C.transpose() + R;
    const Eigen::Matrix<double, 10, 9> K = P0 * C.transpose() * S.inverse();
    const DartState z_batch = prior + K * (y - obs.predicted_markers());
    const StateCovariance P_batch = (StateCovariance::Identity() - K * C) * P0;

    // Same prior in the observer: set P through a reset to p_initial = 1e-3.
    EkfParams q = p;
    q.p_initial = 1e-3;
    q.max_nis = 0.0;  // 2 mm noise against σ = 0.2 mm: the consistency gate would reject it
    DartObserver obs2(q, dart_model());
    obs2.initialise(init, 0.0);
    ASSERT_EQ(obs2.predict(0.0), ObserverStatus::kOk);
    ASSERT_EQ(obs2.update(m), ObserverStatus::kOk);
    EXPECT_LT((obs2.state() - z_batch).norm(), 1e-9) << "trial " << trial;
    EXPECT_LT((obs2.covariance() - P_batch).norm(), 1e-9 * P_batch.norm()) << "trial " << trial;
  }
}

TEST(DartObserver, ProcessNoiseScalesWithTheActualStep) {
  DartObserver obs(ekf_params(), dart_model());
  std::mt19937 rng(23);
  obs.initialise(measure(dart_state(Vec3(0, 0, 2)), rng, 0, 0), 0.0);
  // Hand-held model at rest: Φ is I + position/velocity coupling; velocity variance grows by
  // q·Δt·f_nominal (Eq. 6.29 per nominal step).
  const double p_vx0 = obs.covariance()(model::kVelX, model::kVelX);
  const double dt = 2.0 / ekf_params().nominal_rate;
  ASSERT_EQ(obs.predict(dt), ObserverStatus::kOk);
  EXPECT_NEAR(obs.covariance()(model::kVelX, model::kVelX) - p_vx0,
              2.0 * ekf_params().q_handheld[model::kVelX], 1e-9 * p_vx0);
}

TEST(DartObserver, MissingResidualEqualsDroppingTheMarker) {
  // Eq. 6.28: a missing marker gets ρ = 10⁹ m; that must be the same as leaving it out.
  std::mt19937 rng(24);
  const DartState truth = dart_state(Vec3(0.0, 0.1, 1.6), 0.2, 0.1, Vec3(0, 0, -5));
  EkfParams p = ekf_params();
  p.p_initial = 1e-2;
  p.complete_after_reset = 0;
  DartObserver a(p, dart_model()), b(p, dart_model());
  const AssignedMarkers init = measure(truth, rng, 0, 0);
  a.initialise(init, 0.0);
  b.initialise(init, 0.0);
  ASSERT_EQ(a.predict(0.003), ObserverStatus::kOk);
  ASSERT_EQ(b.predict(0.003), ObserverStatus::kOk);
  AssignedMarkers full = measure(truth, rng, 5e-4, 5e-4);
  AssignedMarkers dropped = full;
  dropped.index[1] = -1;
  full.residual[1] = p.missing_residual;
  ASSERT_EQ(a.update(full), ObserverStatus::kOk);
  ASSERT_EQ(b.update(dropped), ObserverStatus::kOk);
  EXPECT_LT((a.state() - b.state()).norm(), 1e-9);
}

TEST(DartObserver, DegenerateInputNeverProducesNaN) {
  std::mt19937 rng(25);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DartObserver obs(ekf_params(), dart_model());
  EXPECT_EQ(obs.predict(1.0), ObserverStatus::kNotInitialised);
  const DartState truth = dart_state(Vec3(0, 0, 2), 0.1, 0.0);
  obs.initialise(measure(truth, rng, 0, 0), 1.0);
  // Time reversal: rejected, state unchanged.
  const DartState before = obs.state();
  EXPECT_EQ(obs.predict(0.5), ObserverStatus::kTimeReversed);
  EXPECT_EQ(obs.predict(nan), ObserverStatus::kTimeReversed);
  EXPECT_EQ(obs.state(), before);
  // A gap longer than max_dt is reported.
  EXPECT_EQ(obs.predict(1.0 + 2.0 * ekf_params().max_dt), ObserverStatus::kGap);
  // Zero Δt: update only.
  ASSERT_EQ(obs.predict(1.0), ObserverStatus::kOk);
  for (int k = 0; k < ekf_params().complete_after_reset; ++k) {
    ASSERT_EQ(obs.update(measure(truth, rng, 2e-4, 2e-4)), ObserverStatus::kOk);
  }
  AssignedMarkers m = measure(truth, rng, 2e-4, 2e-4);
  m.position[0] = Vec3(nan, 0.0, 2.0);              // NaN marker → ignored
  m.position[2] = m.position[2] + Vec3(1.0, 0, 0);  // 1 m jump → beyond max_innovation
  m.residual[1] = nan;                              // NaN residual → default
  EXPECT_EQ(obs.update(m), ObserverStatus::kOk);
  EXPECT_TRUE(obs.state().allFinite());
  EXPECT_TRUE(obs.covariance().allFinite());
  // No markers at all: nothing to update.
  AssignedMarkers none;
  ASSERT_EQ(obs.predict(1.003), ObserverStatus::kOk);
  EXPECT_EQ(obs.update(none), ObserverStatus::kNoMeasurement);
  // A dart pointing straight up (ϑ = 90°) is singular in Eq. 6.7: reported, filter reset.
  AssignedMarkers up;
  const Vec3 c(0, 0, 2);
  for (int s = 0; s < 3; ++s) up.index[static_cast<std::size_t>(s)] = s;
  up.position = {c + Vec3(0, 0.027, 0), c - Vec3(0, 0.0286, 0), c - Vec3(0, 0.0585, 0)};
  up.residual = {3e-4, 3e-4, 3e-4};
  obs.initialise(up, 2.0);
  const ObserverStatus st = obs.predict(2.003);
  EXPECT_TRUE(st == ObserverStatus::kDiverged || st == ObserverStatus::kOk);
  EXPECT_TRUE(obs.state().allFinite());
}

// Property: random flights, random missing markers and irregular Δt (including 0) keep P
// symmetric positive definite and the estimate finite.
RC_GTEST_PROP(DartObserverProperty, CovarianceStaysSymmetricPositiveDefinite, ()) {
  const auto seed = *rc::gen::inRange<std::uint32_t>(0, 1u << 30);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  DartObserver obs(ekf_params(), dart_model());
  DartState truth = dart_state(Vec3(0.1 * u(rng), 0.1 * u(rng), 2.0), 0.3 * u(rng), 0.2 * u(rng),
                               Vec3(0.3 * u(rng), 2.0 + u(rng), -5.5 + u(rng)));
  truth[model::kOmega1] = -5.0 + 5.0 * u(rng);
  double t = 0.0;
  obs.initialise(measure(truth, rng, 5e-4, 2e-4), t);
  const int switch_at = static_cast<int>(std::abs(u(rng)) * 20.0);
  for (int j = 1; j < test_util::sweep(60, 30); ++j) {
    if (j == switch_at) obs.switch_to_airborne();
    const double dt = (j % 13 == 0) ? 0.0 : (1.0 + 0.5 * u(rng)) / 360.0;
    truth = rk4(truth, dt);
    t += dt;
    RC_ASSERT(obs.predict(t) == ObserverStatus::kOk);
    const int drop = static_cast<int>(std::floor(2.0 * (u(rng) + 1.0))) - 1;  // −1..2 (3 ≈ never)
    (void)obs.update(measure(truth, rng, 5e-4, 2e-4, drop));
    const StateCovariance& P = obs.covariance();
    RC_ASSERT((P - P.transpose()).norm() == 0.0);
    const double lmin = min_eigenvalue(P);
    if (!(lmin > 0.0)) {
      RC_FAIL("P not positive definite at frame " + std::to_string(j) +
              ", min eigenvalue of the correlation matrix " + std::to_string(lmin));
    }
    RC_ASSERT(obs.state().allFinite());
  }
}

TEST(DartObserver, IgnoresLoneMarkersRightAfterAReset) {
  // After the 10⁸ I reset of Eq. 6.39 the prior is discarded: a lone marker cannot fix attitude
  // and rates, so it is ignored until complete_after_reset updates with ≥ 2 markers.
  ASSERT_GE(ekf_params().complete_after_reset, 1);
  std::mt19937 rng(27);
  DartObserver obs(ekf_params(), dart_model());
  const DartState truth = dart_state(Vec3(0, 0, 1.79), 0.1, 0.0, Vec3(0, 1, -5));
  obs.initialise(measure(truth, rng, 2e-4, 2e-4), 0.0);
  obs.switch_to_airborne();
  ASSERT_EQ(obs.predict(0.0), ObserverStatus::kOk);
  AssignedMarkers lone = measure(truth, rng, 2e-4, 2e-4, 1);
  lone.index[0] = -1;  // only B
  EXPECT_EQ(obs.update(lone), ObserverStatus::kNoMeasurement);
  EXPECT_EQ(obs.covariance(), ekf_params().p_airborne * StateCovariance::Identity());
  for (int k = 0; k < ekf_params().complete_after_reset; ++k) {
    EXPECT_EQ(obs.update(measure(truth, rng, 2e-4, 2e-4, k % 3)), ObserverStatus::kOk);
  }
  EXPECT_EQ(obs.complete_updates(), ekf_params().complete_after_reset);
  lone = measure(truth, rng, 2e-4, 2e-4, 1);
  lone.index[0] = -1;
  EXPECT_EQ(obs.update(lone), ObserverStatus::kOk);
}

TEST(DartObserver, FitOfACompleteTripleRecoversPositionAndAttitude) {
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const DartState z = dart_state(Vec3(u(rng), u(rng), 1.5 + u(rng)), 1.2 * u(rng), 1.2 * u(rng));
    const DartState fit =
        DartObserver::fit_complete(measure(z, rng, 0, 0), test::shipped_config().dart);
    EXPECT_LT((fit.head<3>() - z.head<3>()).norm(), 1e-12) << "trial " << trial;
    EXPECT_NEAR(fit[model::kPitch], z[model::kPitch], 1e-12) << "trial " << trial;
    EXPECT_NEAR(fit[model::kYaw], z[model::kYaw], 1e-12) << "trial " << trial;
  }
}

}  // namespace
}  // namespace dartcatch::tracking
