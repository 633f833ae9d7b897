// Dart model (thesis Eq. 6.3–6.21): analytic Jacobians against central finite differences,
// marker geometry, the pitch singularity guard, the hand-held model and real-time safety.

#include "model/dart_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::model {
namespace {

const DartModel& dart() {
  static const DartModel m(test::shipped_config().dart);
  return m;
}

/// A plausible flying dart: speed 2–8 m/s towards −z, angles up to ±0.6 rad, rates ±20 rad/s.
DartState random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  DartState z;
  z << u(rng) * 0.3, u(rng) * 0.3, 1.0 + u(rng), u(rng) * 1.5, u(rng) * 2.5, -5.0 + 3.0 * u(rng),
      u(rng) * 0.6, u(rng) * 0.6, u(rng) * 20.0, u(rng) * 20.0;
  return z;
}

template <int R>
Eigen::Matrix<double, R, kDartStateDim> numeric_jacobian(
    const std::function<Eigen::Matrix<double, R, 1>(const DartState&)>& f, const DartState& z) {
  Eigen::Matrix<double, R, kDartStateDim> J;
  for (int i = 0; i < kDartStateDim; ++i) {
    double h = 1e-6 * std::max(1.0, std::abs(z[i]));
    // Near cos ϑ = 0 the truncation error of the pitch difference grows like h²/cos⁴ ϑ: scale.
    if (i == kPitch) h *= std::min(1.0, std::abs(std::cos(z[kPitch])));
    DartState zp = z, zm = z;
    zp[i] += h;
    zm[i] -= h;
    J.col(i) = (f(zp) - f(zm)) / (2.0 * h);
  }
  return J;
}

template <typename A, typename B>
double relative_error(const A& analytic, const B& numeric) {
  return (analytic - numeric).norm() / std::max(numeric.norm(), 1e-12);
}

TEST(DartModel, ParsesTableA1WithErrataUnits) {
  const DartParams& p = dart().params();
  EXPECT_DOUBLE_EQ(p.l_T, 0.030);
  EXPECT_DOUBLE_EQ(p.l_S, 0.0299);
  EXPECT_DOUBLE_EQ(p.l_B, 0.0556);
  EXPECT_DOUBLE_EQ(p.l_D, 0.027);
  EXPECT_DOUBLE_EQ(p.C_f, 0.065);
  EXPECT_DOUBLE_EQ(p.C_d, 0.008);
  EXPECT_DOUBLE_EQ(p.C_l, 115.0);
}

TEST(DartModel, RejectsUnknownKeyAndOutOfRange) {
  const std::string good =
      "gravity: 9.81\ngeometry: {tip_length: 0.03, marker_f_offset: 0.027, marker_fm_distance: "
      "0.0556, marker_mb_distance: 0.0299}\naerodynamics: {lift: 0.065, damping: 0.008, lever: "
      "115}\nbody: {length: 0.143, barrel_diameter: 0.007, flight_span: 0.035, flight_length: "
      "0.027, mass: 0.02}\n";
  EXPECT_NO_THROW(parse_dart_params(ConfigNode::from_string(good, "dart.yaml")));
  EXPECT_THROW(parse_dart_params(ConfigNode::from_string(good + "typo: 1\n", "dart.yaml")),
               ConfigError);
  std::string bad = good;
  bad.replace(bad.find("lever: 115"), 10, "lever: -1");
  try {
    (void)parse_dart_params(ConfigNode::from_string(bad, "dart.yaml"));
    FAIL() << "negative C_l accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("aerodynamics.lever"), std::string::npos) << e.what();
  }
}

TEST(DartModel, DerivativeJacobianMatchesCentralDifferences) {
  std::mt19937 rng(20260613);
  for (FlightStage u : {FlightStage::kHandHeld, FlightStage::kAirborne}) {
    for (int trial = 0; trial < 2000; ++trial) {
      const DartState z = random_state(rng);
      const DartJacobian Ja = dart().derivative_jacobian(z, u);
      const auto Jn = numeric_jacobian<kDartStateDim>(
          [&](const DartState& s) { return dart().derivative(s, u); }, z);
      ASSERT_LT(relative_error(Ja, Jn), 1e-6)
          << "u=" << int(u) << " z=" << z.transpose() << "\nanalytic\n"
          << Ja << "\nnumeric\n"
          << Jn;
    }
  }
}

TEST(DartModel, MarkerJacobianMatchesCentralDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    DartState z = random_state(rng);
    z[kPitch] *= 4.0;  // the output map has no singularity: test large angles too
    z[kYaw] *= 4.0;
    const OutputJacobian Ca = dart().markers_jacobian(z);
    const auto Cn =
        numeric_jacobian<kMarkerDim>([&](const DartState& s) { return dart().markers(s); }, z);
    ASSERT_LT(relative_error(Ca, Cn), 1e-6) << "z=" << z.transpose();
  }
}

TEST(DartModel, JacobiansNearPitchSingularityStayFiniteAndCorrect) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double half_pi = std::numbers::pi / 2.0;
  // Close to ±90° (cos ϑ from 1e-1 down to 1e-3) but outside the guard band: still exact.
  for (int trial = 0; trial < 500; ++trial) {
    DartState z = random_state(rng);
    z[kPitch] = (trial % 2 ? 1 : -1) * (half_pi - std::pow(10.0, -1.0 - 2.0 * (u(rng) + 1.0) / 2));
    for (FlightStage st : {FlightStage::kHandHeld, FlightStage::kAirborne}) {
      const DartJacobian Ja = dart().derivative_jacobian(z, st);
      const auto Jn = numeric_jacobian<kDartStateDim>(
          [&](const DartState& s) { return dart().derivative(s, st); }, z);
      ASSERT_TRUE(Ja.allFinite()) << z.transpose();
      ASSERT_LT(relative_error(Ja, Jn), 1e-6) << "z=" << z.transpose();
    }
  }
  // Exactly at the singularity: finite, ψ̇ clamped to ω₂ / kMinCosPitch, flagged.
  for (double sign : {1.0, -1.0}) {
    DartState z = random_state(rng);
    z[kPitch] = sign * half_pi;
    EXPECT_TRUE(DartModel::pitch_singular(z));
    const DartState f = dart().derivative(z, FlightStage::kAirborne);
    const DartJacobian J = dart().derivative_jacobian(z, FlightStage::kAirborne);
    EXPECT_TRUE(f.allFinite()) << f.transpose();
    EXPECT_TRUE(J.allFinite());
    EXPECT_NEAR(std::abs(f[kYaw]), std::abs(z[kOmega2]) / kMinCosPitch,
                1e-6 * std::abs(z[kOmega2]) / kMinCosPitch);
    EXPECT_EQ(J(kYaw, kPitch), 0.0);
  }
  DartState z = random_state(rng);
  z[kPitch] = 0.3;
  EXPECT_FALSE(DartModel::pitch_singular(z));
}

TEST(DartModel, ZeroVelocityGivesFiniteDerivativesAndFreeFall) {
  DartState z = DartState::Zero();
  z[kPosZ] = 2.0;
  const DartState f = dart().derivative(z, FlightStage::kAirborne);
  EXPECT_TRUE(f.allFinite());
  EXPECT_DOUBLE_EQ(f[kVelY], -dart().params().gravity);
  EXPECT_TRUE(dart().derivative_jacobian(z, FlightStage::kAirborne).allFinite());
}

TEST(DartModel, HandHeldModelHasTenEntriesWithoutAcceleration) {
  std::mt19937 rng(3);
  const DartState z = random_state(rng);
  const DartState f = dart().derivative(z, FlightStage::kHandHeld);
  EXPECT_EQ(f.head<3>(), z.segment<3>(kVelX));  // Eq. 6.11 (ERRATA)
  EXPECT_TRUE(f.segment<3>(kVelX).isZero());
  EXPECT_EQ(f[kPitch], z[kOmega1]);
  EXPECT_DOUBLE_EQ(f[kYaw], z[kOmega2] / std::cos(z[kPitch]));
  EXPECT_EQ(f[kOmega1], 0.0);
  EXPECT_EQ(f[kOmega2], 0.0);
}

TEST(DartModel, MarkersLieOnTheAxisAtTheModelDistances) {
  std::mt19937 rng(5);
  const DartParams& p = dart().params();
  for (int trial = 0; trial < 200; ++trial) {
    const DartState z = random_state(rng);
    const MarkerVector y = dart().markers(z);
    const Vec3 F = y.segment<3>(0), M = y.segment<3>(3), B = y.segment<3>(6);
    EXPECT_NEAR((M - F).norm(), p.l_B, 1e-12);
    EXPECT_NEAR((B - M).norm(), p.l_S, 1e-12);
    const Vec3 e = DartModel::axis(z);
    EXPECT_NEAR(e.norm(), 1.0, 1e-12);
    EXPECT_LT((M - F).normalized().cross(e).norm(), 1e-9);  // collinear, F→B along e_zD
    EXPECT_GT((B - F).dot(e), 0.0);
    EXPECT_TRUE(DartModel::rotation(z).col(2).isApprox(e));
    EXPECT_NEAR(
        (DartModel::rotation(z).transpose() * DartModel::rotation(z) - Matrix3::Identity()).norm(),
        0.0, 1e-12);
    // Tip ahead of F, towards the board (Eq. 6.40): r_T = r_D − l_T e_zD.
    EXPECT_TRUE(dart().tip(z).isApprox(z.head<3>() - p.l_T * e));
  }
  // Level dart: tip at smaller z than the centre of mass, flights behind.
  DartState z = DartState::Zero();
  EXPECT_DOUBLE_EQ(dart().tip(z).z(), -p.l_T);
  // ϑ > 0 is nose-up: the tip is higher than D (Eq. 6.40: y_T = y_D + l_T sin ϑ).
  z[kPitch] = 0.2;
  EXPECT_GT(dart().tip(z).y(), 0.0);
}

TEST(DartModel, AlignedDartFeelsOnlyGravityAndMisalignmentRestoresIt) {
  DartState z = DartState::Zero();
  z[kVelZ] = -6.0;
  DartState f = dart().derivative(z, FlightStage::kAirborne);
  EXPECT_NEAR(f[kVelX], 0.0, 1e-15);
  EXPECT_NEAR(f[kVelY], -dart().params().gravity, 1e-15);
  EXPECT_NEAR(f[kOmega1], 0.0, 1e-15);
  // Nose up (α_x > 0): the restoring moment pitches it down (ω̇₁ < 0) and lifts the dart.
  z[kPitch] = 0.1;
  f = dart().derivative(z, FlightStage::kAirborne);
  EXPECT_LT(f[kOmega1], 0.0);
  EXPECT_GT(f[kVelY], -dart().params().gravity);
  // Small-angle pitch frequency ω_n = v sqrt(C_f C_l) (ERRATA: ≈ 2.6 Hz at 6 m/s).
  const double wn = 6.0 * std::sqrt(dart().params().C_f * dart().params().C_l);
  EXPECT_NEAR(wn / (2.0 * std::numbers::pi), 2.6, 0.05);
  EXPECT_NEAR(-f[kOmega1] / 0.1, wn * wn, 0.01 * wn * wn);
  // Yaw to the right (ψ > 0 turns e_zD towards +x): α_y > 0, ω̇₂ < 0.
  z[kPitch] = 0.0;
  z[kYaw] = 0.1;
  EXPECT_GT(DartModel::angles_of_attack(z)[1], 0.0);
  EXPECT_LT(dart().derivative(z, FlightStage::kAirborne)[kOmega2], 0.0);
}

TEST(DartModel, EvaluationsDoNotAllocate) {
  std::mt19937 rng(9);
  const DartState z = random_state(rng);
  (void)dart();  // the shared model is built (config loaded) on first use: not part of the step
  test::AllocationScope scope;
  DartState f = dart().derivative(z, FlightStage::kAirborne);
  DartJacobian J = dart().derivative_jacobian(z, FlightStage::kAirborne);
  MarkerVector y = dart().markers(z);
  OutputJacobian C = dart().markers_jacobian(z);
  Vec3 t = dart().tip(z);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(f.allFinite() && J.allFinite() && y.allFinite() && C.allFinite() && t.allFinite());
}

}  // namespace
}  // namespace dartcatch::model
