// The frame-mode fit (calibration/oscillation_fit.hpp, thesis Sect. 7.3, Fig. 7.10, Eq. 5.5):
// on synthetic free oscillations with a known f₀, ζ and noise it finds them within its own
// confidence interval; it refuses a record that is too short and one without an oscillation
// above the noise.

#include "calibration/oscillation_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace dartcatch::calibration {
namespace {

constexpr double kRate = 360.0;  // camera frame rate [Hz]

std::vector<double> signal(double f0, double zeta, double amplitude, double noise, double seconds,
                           unsigned seed, double phase = 0.4) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<double> x;
  for (int k = 0; k < static_cast<int>(seconds * kRate); ++k) {
    x.push_back(damped_oscillation(k / kRate, amplitude, zeta, f0, phase, 0.0012) + n(rng));
  }
  return x;
}

TEST(AmplitudeSpectrum, PeaksAtTheSineFrequency) {
  std::vector<double> x;
  for (int k = 0; k < 720; ++k)
    x.push_back(0.3 + std::sin(2.0 * std::numbers::pi * 6.0 * k / kRate));
  const Spectrum s = amplitude_spectrum(x, kRate);
  ASSERT_EQ(s.frequency.size(), 361u);
  // 6 Hz is bin 12 of a 2 s record; the DFT amplitude of a unit sine there is 1, the mean is gone.
  EXPECT_NEAR(s.frequency[12], 6.0, 1e-12);
  EXPECT_NEAR(s.amplitude[12], 1.0, 1e-9);
  EXPECT_NEAR(s.amplitude[0], 0.0, 1e-9);
}

TEST(OscillationFit, FindsAKnownModeWithinItsInterval) {
  // The thesis's frame (Sect. 7.3: ≈ 6 Hz, ζ ≈ 0.037) and the typical_lab truth (−6 %, −20 %),
  // 2 mm amplitude, 0.15 mm camera noise, 3 s of free oscillation.
  struct Case {
    double f0, zeta;
  };
  for (const Case c : {Case{6.0, 0.037}, Case{5.64, 0.024}, Case{9.0, 0.08}}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const OscillationFit fit =
          fit_damped_oscillation(signal(c.f0, c.zeta, 0.002, 1.5e-4, 3.0, seed), kRate);
      ASSERT_EQ(fit.status, OscillationStatus::kOk) << fit.message;
      EXPECT_NEAR(fit.frequency, c.f0, 2.0 * fit.frequency_ci95)
          << "f0 " << c.f0 << " seed " << seed;
      EXPECT_NEAR(fit.damping, c.zeta, 2.0 * fit.damping_ci95)
          << "zeta " << c.zeta << " seed " << seed;
      EXPECT_LT(fit.frequency_ci95, 0.01 * c.f0);
      EXPECT_LT(fit.damping_ci95, 0.2 * c.zeta);
      EXPECT_NEAR(fit.amplitude, 0.002, 1e-4);
      EXPECT_NEAR(fit.residual_rms, 1.5e-4, 2e-5);
      // The DFT start of Fig. 7.10 is within one bin (1/3 Hz) of the mode.
      EXPECT_NEAR(fit.spectrum.peak_frequency, c.f0, kRate / (3.0 * kRate));
    }
  }
}

TEST(OscillationFit, WithoutNoiseItIsExact) {
  const OscillationFit fit = fit_damped_oscillation(signal(6.0, 0.037, 0.002, 0.0, 2.0, 1), kRate);
  ASSERT_EQ(fit.status, OscillationStatus::kOk) << fit.message;
  EXPECT_NEAR(fit.frequency, 6.0, 1e-7);
  EXPECT_NEAR(fit.damping, 0.037, 1e-7);
  EXPECT_NEAR(fit.offset, 0.0012, 1e-9);
}

TEST(OscillationFit, RefusesARecordTooShort) {
  const OscillationFit few = fit_damped_oscillation(signal(6.0, 0.037, 0.002, 1e-4, 0.1, 1), kRate);
  EXPECT_EQ(few.status, OscillationStatus::kTooShort);
  EXPECT_NE(few.message.find("too short"), std::string::npos) << few.message;
  // 0.4 s = 144 samples, but only 2.4 periods of 6 Hz.
  const OscillationFit periods =
      fit_damped_oscillation(signal(6.0, 0.037, 0.002, 1e-4, 0.4, 1), kRate);
  EXPECT_EQ(periods.status, OscillationStatus::kTooShort);
  EXPECT_NE(periods.message.find("periods"), std::string::npos) << periods.message;
}

TEST(OscillationFit, RefusesAMoveThatDidNotExciteTheMode) {
  // Noise alone, and an amplitude of a tenth of the noise.
  for (double amplitude : {0.0, 1.5e-5}) {
    const OscillationFit fit =
        fit_damped_oscillation(signal(6.0, 0.037, amplitude, 1.5e-4, 3.0, 7), kRate);
    EXPECT_NE(fit.status, OscillationStatus::kOk) << "amplitude " << amplitude;
    EXPECT_EQ(fit.status, OscillationStatus::kNotExcited) << fit.message;
    EXPECT_NE(fit.message.find("did not excite the mode"), std::string::npos) << fit.message;
  }
}

TEST(OscillationFit, RefusesAFitThatDidNotConverge) {
  OscillationFitOptions o;
  o.lm.max_iterations = 1;
  const OscillationFit fit =
      fit_damped_oscillation(signal(6.0, 0.037, 0.002, 1.5e-4, 3.0, 2), kRate, o);
  EXPECT_EQ(fit.status, OscillationStatus::kNotConverged);
  EXPECT_NE(fit.message.find("did not converge"), std::string::npos) << fit.message;
}

TEST(LevenbergMarquardt, FitsAnExponentialAndItsCovariance) {
  // y = a e^{b t} with known a, b: the fit and σ̂²(JᵀJ)⁻¹ of a linear-in-noise problem.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.01);
  std::vector<double> t, y;
  for (int k = 0; k < 200; ++k) {
    t.push_back(0.01 * k);
    y.push_back(2.0 * std::exp(-1.3 * t.back()) + n(rng));
  }
  const ResidualFunction f = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    r.resize(200);
    if (J) J->resize(200, 2);
    for (int k = 0; k < 200; ++k) {
      const double e = std::exp(p[1] * t[k]);
      r[k] = p[0] * e - y[k];
      if (J) (*J)(k, 0) = e, (*J)(k, 1) = p[0] * t[k] * e;
    }
    return true;
  };
  const LmResult r = levenberg_marquardt(f, Eigen::Vector2d(1.0, 0.0));
  ASSERT_EQ(r.status, LmStatus::kConverged);
  EXPECT_NEAR(r.x[0], 2.0, 3.0 * std::sqrt(r.covariance(0, 0)));
  EXPECT_NEAR(r.x[1], -1.3, 3.0 * std::sqrt(r.covariance(1, 1)));
  EXPECT_LT(std::sqrt(r.covariance(1, 1)), 0.02);
}

}  // namespace
}  // namespace dartcatch::calibration
