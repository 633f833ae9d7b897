#pragma once
// Design of the input shapers (thesis ch. 5 with ERRATA.md, plus EI and a band-robust shaper):
// impulse sequences realised at the controller's sample rate, notch coefficients, and the
// analysis functions (frequency response, residual vibration) used by tests, the robustness
// study (dartcatch-cli shaper-robustness) and docs/input-shaping.md.
//
// Sample rounding: every impulse time is a whole number of samples (rounded once per ZV stage,
// Eq. 5.7), and the EI / robust designs are evaluated with the rounded times, so the promised
// residual vibration bound holds for the filter that actually runs. The DC gain is exactly 1
// by construction: InputShaper forms y = x[n_last] + Σ_i A_i (x[n_i] − x[n_last]) (the last
// amplitude is implicitly 1 − Σ A_i), so a constant input is reproduced bit-exactly.
// Everything here allocates and may throw: not real-time safe; call at construction/staging.

#include <complex>
#include <vector>

#include "motion/shaper_params.hpp"

namespace dartcatch::motion {

/// One impulse of an FIR shaper: y[k] += amplitude · x[k − delay].
struct Impulse {
  int delay = 0;           ///< [samples] of T_s
  double amplitude = 0.0;  ///< [1]
};

/// Eq. 5.2: H(z) = β (1 − 2 cos Ω_n z⁻¹ + z⁻²) / (1 − 2β cos Ω_n z⁻¹ + (2β − 1) z⁻²).
struct NotchCoefficients {
  double beta = 1.0;       ///< β = 1 / (1 + tan(π Δf / f_s)) (ERRATA, not Eq. 5.4 as printed)
  double cos_omega = 1.0;  ///< cos Ω_n, Ω_n = 2π f_n / f_s (Eq. 5.3)
};

struct ShaperDesign {
  ShaperType type = ShaperType::kNone;
  double sample_time = 0.0;       ///< T_s [s]
  std::vector<Impulse> impulses;  ///< FIR types: sorted by delay, positive, Σ = 1 (none: {0, 1})
  NotchCoefficients notch;        ///< kNotch only
  int half_period = 0;            ///< n_d [samples] of Eq. 5.7 (ZV/ZVD/EI), 0 otherwise
  double k = 0.0;                 ///< K of Eq. 5.7 (ZV/ZVD/EI), 0 otherwise
  int stages = 0;                 ///< robust: number of cascaded ZV stages
  std::vector<double> stage_frequencies;  ///< robust: zero frequency of each stage [Hz]

  [[nodiscard]] bool is_fir() const { return type != ShaperType::kNotch; }
  /// FIR: delay of the last impulse [samples] (the delay line needs length()+1 samples);
  /// notch: 0.
  [[nodiscard]] int length() const;
  /// FIR: length() · T_s [s], the time the shaper adds to a move. Notch: the time in which the
  /// envelope r^k of its poles (r = √(2β − 1)) decays to 2 % [s].
  [[nodiscard]] double duration() const;
};

/// Designs the shaper for validated `params` (calls validate_shaper_params first). Throws
/// std::invalid_argument naming the field if the design is impossible (e.g. the robust band
/// cannot be met with robust_max_stages, or the shaper is longer than max_duration).
[[nodiscard]] ShaperDesign design_shaper(const ShaperParams& params);

/// Frequency response H(e^{j 2π f T_s}) of the designed filter at `f` [Hz].
[[nodiscard]] std::complex<double> frequency_response(const ShaperDesign& design, double f);

/// Residual vibration V of a damped oscillator with natural frequency `f` [Hz] and damping
/// `zeta` driven through the impulse sequence, relative to the unshaped input's vibration at
/// the same instant (any time after both inputs have ended; 1 = no reduction):
///   V = |Σ_i A_i e^{ζω t_i} e^{j ω √(1−ζ²) t_i}|,  ω = 2π f, t_i = n_i T_s.
/// Singer & Seering's V carries an extra factor e^{−ζω t_N}, i.e. compares with the unshaped
/// vibration t_N earlier and so credits the shaper with the decay during its own length; the
/// same-instant ratio used here is what the frame does at catch time and is the stricter one
/// (ZV/ZVD zeros are the same).
[[nodiscard]] double residual_vibration(const std::vector<Impulse>& impulses, double sample_time,
                                        double f, double zeta);

/// Largest contiguous frequency interval [lo, hi] [Hz] around `f0` in which
/// residual_vibration ≤ v_tol (1 + 1e-9), scanned with relative step 1e-4 up to ±90 % (FIR).
struct FrequencyBand {
  double lo = 0.0;
  double hi = 0.0;
};
[[nodiscard]] FrequencyBand tolerable_band(const ShaperDesign& design, double f0, double zeta,
                                           double v_tol);

/// Convolution of two impulse sequences (delays add, equal delays merged, sorted).
[[nodiscard]] std::vector<Impulse> convolve(const std::vector<Impulse>& a,
                                            const std::vector<Impulse>& b);

}  // namespace dartcatch::motion
