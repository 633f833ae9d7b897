// The dart step's fit (calibration/dart_fit.hpp, thesis Eq. 6.20/6.21): on flights drawn from the
// model itself with known constants, marker noise, dropouts and ghosts, it recovers C_f, C_d, C_l
// within its intervals; it refuses too few flights, a flight too short and data whose intervals
// are wider than the values. The marker spacing is the mean distance of the assigned pairs.

#include "calibration/dart_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "config/config.hpp"

namespace dartcatch::calibration {
namespace {

struct Synthetic {
  model::DartParams truth;
  std::vector<Flight> flights;
};

/// `n` flights of `seconds` at 360 Hz from release-like states, markers with σ = `noise` [m],
/// 5 % of the markers missing; the initial states handed to the fit are the true ones disturbed
/// (as the EKF's would be).
Synthetic make_flights(int n, double seconds, double noise, unsigned seed) {
  Synthetic s;
  const model::DartParams configured = config::load_config().dart;
  s.truth = configured;
  s.truth.C_f *= 1.10;
  s.truth.C_d *= 0.90;
  s.truth.C_l *= 1.10;
  const model::DartModel truth(s.truth);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::bernoulli_distribution missing(0.05);
  for (int i = 0; i < n; ++i) {
    const double speed = 5.75 + 0.75 * u(rng), elevation = 0.15 + 0.1 * u(rng);
    model::DartState z0;
    z0 << 0.05 * u(rng), 0.1 * u(rng), 1.85, 0.1 * u(rng), speed * std::sin(elevation),
        -speed * std::cos(elevation), elevation + 0.1 * u(rng), 0.1 * u(rng), -5.0 + 5.0 * u(rng),
        0.5 + 2.0 * u(rng);
    Flight f;
    for (int k = 0; k < static_cast<int>(seconds * 360.0); ++k) {
      MarkerFrame fr;
      fr.time = k / 360.0;
      f.frames.push_back(fr);
    }
    std::vector<model::MarkerVector> y;
    EXPECT_TRUE(predict_markers(truth, z0, f.frames, 1e-4, y));
    for (std::size_t k = 0; k < f.frames.size(); ++k) {
      for (std::size_t m = 0; m < 3; ++m) {
        f.frames[k].present[m] = !missing(rng);
        f.frames[k].position[m] = y[k].segment<3>(static_cast<Eigen::Index>(3 * m)) +
                                  noise * Vec3(gauss(rng), gauss(rng), gauss(rng));
      }
    }
    f.initial_state = z0;
    for (int j = 0; j < 3; ++j) f.initial_state[j] += 1e-3 * gauss(rng);
    for (int j = 3; j < 6; ++j) f.initial_state[j] += 0.05 * gauss(rng);
    for (int j = 6; j < 8; ++j) f.initial_state[j] += 0.01 * gauss(rng);
    for (int j = 8; j < 10; ++j) f.initial_state[j] += 1.0 * gauss(rng);
    s.flights.push_back(f);
  }
  return s;
}

model::DartParams configured() { return config::load_config().dart; }

TEST(DartFit, RecoversKnownConstantsWithinTheirIntervals) {
  const Synthetic s = make_flights(12, 0.3, 3e-4, 1);
  const DartFitResult r = fit_dart_aerodynamics(configured(), s.flights);
  ASSERT_EQ(r.status, DartFitStatus::kOk) << r.message;
  const Vec3 truth(s.truth.C_f, s.truth.C_d, s.truth.C_l);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(r.value[j], truth[j], 2.0 * r.ci95[j]) << "constant " << j;
    EXPECT_LT(r.ci95[j], 0.5 * truth[j]) << "constant " << j;
  }
  // The flights' own model: the residual is the marker noise.
  EXPECT_NEAR(r.residual_rms, 3e-4, 3e-5);
  EXPECT_GT(r.initial_residual_rms, 3.0 * r.residual_rms);
  EXPECT_EQ(r.states.size(), 12u);
}

TEST(DartFit, DropsGhostsTheAssignmentTook) {
  Synthetic s = make_flights(12, 0.3, 3e-4, 2);
  // In every tenth frame of each flight the back marker is a reflection 4 cm away.
  int ghosts = 0;
  for (Flight& f : s.flights) {
    for (std::size_t k = 5; k < f.frames.size(); k += 10) {
      f.frames[k].present[2] = true;
      f.frames[k].position[2] += Vec3(0.04, -0.01, 0.0);
      ++ghosts;
    }
  }
  const DartFitResult r = fit_dart_aerodynamics(configured(), s.flights);
  ASSERT_EQ(r.status, DartFitStatus::kOk) << r.message;
  EXPECT_GE(r.markers_rejected, ghosts);
  EXPECT_LT(r.markers_rejected, ghosts + 20);
  EXPECT_NEAR(r.residual_rms, 3e-4, 3e-5);
  EXPECT_NEAR(r.value[0], s.truth.C_f, 2.0 * r.ci95[0]);
}

TEST(DartFit, RefusesTooFewFlights) {
  const Synthetic s = make_flights(4, 0.3, 3e-4, 3);
  const DartFitResult r = fit_dart_aerodynamics(configured(), s.flights);
  EXPECT_EQ(r.status, DartFitStatus::kTooFewFlights);
  EXPECT_NE(r.message.find("too few flights: 4 given, at least 10 needed"), std::string::npos)
      << r.message;
}

TEST(DartFit, RefusesAFlightTooShort) {
  Synthetic s = make_flights(12, 0.3, 3e-4, 4);
  s.flights[7].frames.resize(30);
  const DartFitResult r = fit_dart_aerodynamics(configured(), s.flights);
  EXPECT_EQ(r.status, DartFitStatus::kFlightTooShort);
  EXPECT_NE(r.message.find("flight 7 is too short"), std::string::npos) << r.message;
}

TEST(DartFit, RefusesAFitThatDidNotConverge) {
  const Synthetic s = make_flights(10, 0.3, 3e-4, 8);
  DartFitOptions o;
  o.max_iterations = 1;  // one step from disturbed starts cannot meet the tolerances
  const DartFitResult r = fit_dart_aerodynamics(configured(), s.flights, o);
  EXPECT_EQ(r.status, DartFitStatus::kNotConverged);
  EXPECT_NE(r.message.find("did not converge in 1 iterations"), std::string::npos) << r.message;
}

TEST(DartFit, RefusesIntervalsWiderThanTheValues) {
  // 60 ms of each flight with 5 mm of noise cannot resolve the constants.
  const Synthetic s = make_flights(10, 0.06, 5e-3, 5);
  DartFitOptions o;
  o.min_frames = 15;
  const DartFitResult r = fit_dart_aerodynamics(configured(), s.flights, o);
  EXPECT_NE(r.status, DartFitStatus::kOk);
  EXPECT_EQ(r.status, DartFitStatus::kIntervalTooWide) << r.message;
  EXPECT_NE(r.message.find("wider than the value"), std::string::npos) << r.message;
}

TEST(MarkerSpacing, IsTheMeanDistanceOfTheAssignedPairs) {
  const Synthetic s = make_flights(10, 0.3, 3e-4, 7);
  const MarkerSpacing m = measure_marker_spacing(s.flights);
  EXPECT_GT(m.pairs_fm, 900);
  EXPECT_GT(m.pairs_mb, 900);
  // 0.3 mm noise: the mean within 0.03 mm (its noise bias 2σ²/l is ≤ 0.006 mm here).
  EXPECT_NEAR(m.l_B, s.truth.l_B, 3e-5);
  EXPECT_NEAR(m.l_S, s.truth.l_S, 3e-5);
  EXPECT_GT(m.l_B_ci95, 0.0);
  EXPECT_LT(m.l_B_ci95, 3e-5);
}

TEST(DartFit, PredictionMatchesAFineIntegration) {
  // The fit's RK4 with 0.5 ms steps against 10 µs steps: far below the marker noise.
  const Synthetic s = make_flights(1, 0.35, 0.0, 6);
  const model::DartModel m(s.truth);
  std::vector<model::MarkerVector> coarse, fine;
  ASSERT_TRUE(predict_markers(m, s.flights[0].initial_state, s.flights[0].frames, 5e-4, coarse));
  ASSERT_TRUE(predict_markers(m, s.flights[0].initial_state, s.flights[0].frames, 1e-5, fine));
  double worst = 0.0;
  for (std::size_t k = 0; k < fine.size(); ++k)
    worst = std::max(worst, (coarse[k] - fine[k]).norm());
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace dartcatch::calibration
