#include "calibration/oscillation_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>

namespace dartcatch::calibration {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kZ95 = 1.959964;  ///< two-sided 95 % quantile of the normal distribution

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

OscillationFit refuse(OscillationFit fit, OscillationStatus s, std::string why) {
  fit.status = s;
  fit.message = std::move(why);
  return fit;
}

}  // namespace

Spectrum amplitude_spectrum(const std::vector<double>& x, double sample_rate) {
  Spectrum s;
  const std::size_t n = x.size();
  if (n < 2 || !(sample_rate > 0.0)) return s;
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  const std::size_t bins = n / 2 + 1;
  s.frequency.resize(bins);
  s.amplitude.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    double re = 0.0, im = 0.0;
    const double w = kTwoPi * static_cast<double>(k) / static_cast<double>(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double a = w * static_cast<double>(j);
      re += (x[j] - mean) * std::cos(a);
      im -= (x[j] - mean) * std::sin(a);
    }
    s.frequency[k] = static_cast<double>(k) * sample_rate / static_cast<double>(n);
    s.amplitude[k] = 2.0 * std::hypot(re, im) / static_cast<double>(n);
  }
  return s;
}

double damped_oscillation(double t, double amplitude, double damping, double frequency,
                          double phase, double offset) {
  const double w0 = kTwoPi * frequency;
  const double wd = w0 * std::sqrt(1.0 - damping * damping);
  return amplitude * std::exp(-damping * w0 * t) * std::sin(wd * t + phase) + offset;  // Eq. 5.5
}

OscillationFit fit_damped_oscillation(const std::vector<double>& x, double sample_rate,
                                      const OscillationFitOptions& o) {
  OscillationFit fit;
  const int n = static_cast<int>(x.size());
  if (n < o.min_samples) {
    return refuse(fit, OscillationStatus::kTooShort,
                  "the record is too short: " + std::to_string(n) + " samples, at least " +
                      std::to_string(o.min_samples) + " needed");
  }
  // Fig. 7.10: the DFT's peak in the search band starts the fit.
  fit.spectrum = amplitude_spectrum(x, sample_rate);
  const Spectrum& sp = fit.spectrum;
  const double f_hi = std::min(o.max_frequency, 0.45 * sample_rate);
  std::size_t peak = 0;
  for (std::size_t k = 1; k < sp.frequency.size(); ++k) {
    if (sp.frequency[k] < o.min_frequency || sp.frequency[k] > f_hi) continue;
    if (peak == 0 || sp.amplitude[k] > sp.amplitude[peak]) peak = k;
  }
  if (peak == 0) {
    return refuse(fit, OscillationStatus::kTooShort,
                  "the record is too short to resolve " + fmt(o.min_frequency) + " Hz");
  }
  double f_peak = sp.frequency[peak];
  if (peak + 1 < sp.frequency.size()) {  // parabola through the peak and its neighbours
    const double a = sp.amplitude[peak - 1], b = sp.amplitude[peak], c = sp.amplitude[peak + 1];
    const double den = a - 2.0 * b + c;
    if (den < 0.0) f_peak += 0.5 * (a - c) / den * (sample_rate / n);
  }
  fit.spectrum.peak_frequency = f_peak;
  fit.spectrum.peak_amplitude = sp.amplitude[peak];
  const double duration = n / sample_rate;
  if (duration * f_peak < o.min_periods) {
    return refuse(fit, OscillationStatus::kTooShort,
                  "the record is too short: " + fmt(duration) + " s holds " +
                      fmt(duration * f_peak) + " periods of the " + fmt(f_peak) +
                      " Hz peak, at least " + fmt(o.min_periods) + " needed");
  }

  // Eq. 5.5 in the parameters p = [A, ζ, f₀, φ, c]; analytic Jacobian.
  const ResidualFunction residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r,
                                         Eigen::MatrixXd* J) {
    const double A = p[0], zeta = p[1], f0 = p[2], phi = p[3], c = p[4];
    if (!(zeta > -0.5 && zeta < 0.999 && f0 > 0.0)) return false;
    const double w0 = kTwoPi * f0, s = std::sqrt(1.0 - zeta * zeta), wd = w0 * s;
    r.resize(n);
    if (J != nullptr) J->resize(n, 5);
    for (int k = 0; k < n; ++k) {
      const double t = k / sample_rate;
      const double e = std::exp(-zeta * w0 * t), sn = std::sin(wd * t + phi);
      const double cs = std::cos(wd * t + phi);
      r[k] = A * e * sn + c - x[static_cast<std::size_t>(k)];
      if (J == nullptr) continue;
      (*J)(k, 0) = e * sn;
      (*J)(k, 1) = A * e * (-w0 * t * sn + cs * w0 * t * (-zeta / s));
      (*J)(k, 2) = A * e * kTwoPi * t * (-zeta * sn + s * cs);
      (*J)(k, 3) = A * e * cs;
      (*J)(k, 4) = 1.0;
    }
    return true;
  };
  // Starts: the peak's frequency and amplitude, a light damping, four phases; the best wins.
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  LmResult best;
  bool have = false;
  for (int q = 0; q < 4; ++q) {
    Eigen::VectorXd p0(5);
    p0 << 2.0 * sp.amplitude[peak], 0.05, f_peak, 0.5 * std::numbers::pi * q, mean;
    LmResult r = levenberg_marquardt(residuals, p0, o.lm);
    if (r.status == LmStatus::kFailed) continue;
    if (!have || r.cost < best.cost) {
      best = std::move(r);
      have = true;
    }
  }
  if (!have || best.status != LmStatus::kConverged) {
    return refuse(fit, OscillationStatus::kNotConverged,
                  std::string("the damped-oscillation fit (Eq. 5.5) did not converge: ") +
                      (have ? to_string(best.status) : "no start could be evaluated"));
  }
  fit.iterations = best.iterations;
  fit.amplitude = best.x[0];
  fit.damping = best.x[1];
  fit.frequency = best.x[2];
  fit.phase = best.x[3];
  fit.offset = best.x[4];
  if (fit.amplitude < 0.0) {  // A sin(θ) = (−A) sin(θ + π)
    fit.amplitude = -fit.amplitude;
    fit.phase += std::numbers::pi;
  }
  fit.phase = std::remainder(fit.phase, kTwoPi);
  fit.residual_rms = std::sqrt(best.residual.squaredNorm() / n);
  if (best.covariance.size() == 25) {
    fit.damping_ci95 = kZ95 * std::sqrt(std::max(best.covariance(1, 1), 0.0));
    fit.frequency_ci95 = kZ95 * std::sqrt(std::max(best.covariance(2, 2), 0.0));
  }
  if (fit.amplitude < o.min_signal_to_noise * fit.residual_rms) {
    return refuse(fit, OscillationStatus::kNotExcited,
                  "the move did not excite the mode: fitted amplitude " + fmt(fit.amplitude) +
                      " is below " + fmt(o.min_signal_to_noise) + " × the residual RMS " +
                      fmt(fit.residual_rms));
  }
  if (!(fit.damping >= 0.0 && fit.damping < 1.0)) {
    return refuse(fit, OscillationStatus::kNotConverged,
                  "the fitted damping ratio " + fmt(fit.damping) + " lies outside [0, 1)");
  }
  if (best.covariance.size() != 25 || !(fit.frequency_ci95 < fit.frequency) ||
      !(fit.damping_ci95 < fit.damping)) {
    return refuse(fit, OscillationStatus::kNotConverged,
                  "the fit cannot resolve the mode: f0 = " + fmt(fit.frequency) + " ± " +
                      fmt(fit.frequency_ci95) + " Hz, zeta = " + fmt(fit.damping) + " ± " +
                      fmt(fit.damping_ci95));
  }
  fit.status = OscillationStatus::kOk;
  return fit;
}

}  // namespace dartcatch::calibration
