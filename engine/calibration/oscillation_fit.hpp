#pragma once
// The frame mode from a measured free oscillation (thesis Sect. 7.3, Fig. 7.10): the DFT of the
// end effector's deviation from the forward kinematics after a test move gives the peak
// frequency; a Levenberg–Marquardt fit of the damped oscillation of Eq. 5.5,
//
//   x(t) = A e^{−ζω₀t} sin(ω_d t + φ) + c,   ω_d = ω₀ √(1 − ζ²),   ω₀ = 2π f₀,
//
// started there, gives f₀ and ζ for the input shaper (shaper.yaml frequency, damping; Eq. 7.7).
// Offline: allocates, not real-time safe. Refusals are values (OscillationStatus) with a message
// a commissioning engineer can act on.

#include <string>
#include <vector>

#include "calibration/least_squares.hpp"

namespace dartcatch::calibration {

/// One-sided amplitude spectrum |X(f)| of a uniformly sampled signal with its mean removed
/// (Fig. 7.10), on the bins f_k = k f_s / N, k = 0 … N/2.
struct Spectrum {
  std::vector<double> frequency;  ///< [Hz]
  std::vector<double> amplitude;  ///< 2|X_k|/N [unit of the signal]
  double peak_frequency = 0.0;    ///< largest bin above DC, refined by a parabola [Hz]
  double peak_amplitude = 0.0;    ///< its amplitude [unit of the signal]
};

/// Direct DFT (N ≤ a few thousand samples: a test move's seconds at 360 Hz). `sample_rate` [Hz].
[[nodiscard]] Spectrum amplitude_spectrum(const std::vector<double>& x, double sample_rate);

struct OscillationFitOptions {
  int min_samples = 64;         ///< fewer samples: kTooShort [1]
  double min_periods = 3.0;     ///< the record must span this many periods of the peak [1]
  double min_frequency = 0.5;   ///< peak search band [Hz]
  double max_frequency = 50.0;  ///< … (clamped to 0.45 f_s) [Hz]
  /// The fitted initial amplitude |A| must exceed this many residual RMS, else kNotExcited [1].
  double min_signal_to_noise = 5.0;
  LmOptions lm{};
};

enum class OscillationStatus {
  kOk,
  kTooShort,      ///< too few samples or periods to resolve the mode
  kNotExcited,    ///< no oscillation above the noise: the move did not excite the mode
  kNotConverged,  ///< the fit did not converge, or ζ left [0, 1)
};

/// Eq. 5.5 with its parameters and their 95 % confidence half-widths (1.96 σ of the
/// Gauss–Newton covariance at the optimum).
struct OscillationFit {
  OscillationStatus status = OscillationStatus::kNotConverged;
  std::string message;                           ///< why, when not kOk
  double frequency = 0.0, frequency_ci95 = 0.0;  ///< f₀ [Hz]
  double damping = 0.0, damping_ci95 = 0.0;      ///< ζ [1]
  double amplitude = 0.0;                        ///< A [unit of the signal]
  double phase = 0.0;                            ///< φ [rad]
  double offset = 0.0;                           ///< c [unit of the signal]
  double residual_rms = 0.0;                     ///< [unit of the signal]
  int iterations = 0;
  Spectrum spectrum;  ///< the DFT the fit started from
};

/// x(t) of Eq. 5.5 for parameters [A, ζ, f₀, φ, c].
[[nodiscard]] double damped_oscillation(double t, double amplitude, double damping,
                                        double frequency, double phase, double offset);

/// Fits Eq. 5.5 to x[k] sampled at t_k = k / sample_rate (the first sample at t = 0: the start
/// of the free oscillation, after the move has ended).
[[nodiscard]] OscillationFit fit_damped_oscillation(const std::vector<double>& x,
                                                    double sample_rate,
                                                    const OscillationFitOptions& options = {});

}  // namespace dartcatch::calibration
