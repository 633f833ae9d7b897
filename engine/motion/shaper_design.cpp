#include "motion/shaper_design.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace dartcatch::motion {
namespace {

constexpr double kPi = std::numbers::pi;

/// n_d and K of Eq. 5.7 as corrected in ERRATA.md: half a damped period, rounded to samples.
int half_period_samples(double f, double zeta, double sample_time) {
  return static_cast<int>(
      std::lround(1.0 / (2.0 * f * std::sqrt(1.0 - zeta * zeta) * sample_time)));
}
double zv_k(double zeta) { return std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta)); }

std::vector<Impulse> normalised(std::vector<Impulse> v) {
  double sum = 0.0;
  for (const Impulse& i : v) sum += i.amplitude;
  for (Impulse& i : v) i.amplitude /= sum;
  return v;
}

/// Eq. 5.6: ZV with zero vibration at f (damping ζ).
std::vector<Impulse> zv_impulses(double f, double zeta, double sample_time) {
  const int nd = half_period_samples(f, zeta, sample_time);
  const double k = zv_k(zeta);
  return {{0, 1.0 / (1.0 + k)}, {nd, k / (1.0 + k)}};
}

/// EI with the undamped amplitudes (1+V)/4, (1−V)/2, (1+V)/4 at 0, T_d/2, T_d, weighted by
/// K^i as Eq. 5.8 does for ZVD (the damped generalisation), with the level parameter `v`.
std::vector<Impulse> ei_impulses(int nd, double k, double v) {
  return normalised(
      {{0, (1.0 + v) / 4.0}, {nd, (1.0 - v) / 2.0 * k}, {2 * nd, (1.0 + v) / 4.0 * k * k}});
}

/// Peak of V over the central hump of an EI shaper (between its two zeros).
double ei_hump(const std::vector<Impulse>& imp, double sample_time, double f0, double zeta,
               double half_width) {
  auto v = [&](double f) { return residual_vibration(imp, sample_time, f, zeta); };
  double peak = 0.0;
  double at = f0;
  constexpr int kN = 400;
  const double step = 2.0 * half_width * f0 / kN;
  for (int i = 0; i <= kN; ++i) {
    const double f = f0 * (1.0 - half_width) + step * i;
    if (v(f) > peak) {
      peak = v(f);
      at = f;
    }
  }
  // Refine the maximum by golden-section search within one grid step either side.
  double a = at - step;
  double b = at + step;
  constexpr double kG = 0.6180339887498949;
  for (int it = 0; it < 60; ++it) {
    const double c = b - kG * (b - a);
    const double d = a + kG * (b - a);
    (v(c) > v(d) ? b : a) = (v(c) > v(d) ? d : c);
  }
  return std::max(peak, v(0.5 * (a + b)));
}

double band_peak(const std::vector<Impulse>& imp, double sample_time, double f0, double zeta,
                 double delta, int n) {
  double peak = 0.0;
  const int kN = n;
  for (int i = 0; i <= kN; ++i) {
    const double f = f0 * (1.0 - delta + 2.0 * delta * i / kN);
    peak = std::max(peak, residual_vibration(imp, sample_time, f, zeta));
  }
  return peak;
}

/// Robust shaper: m cascaded ZV stages (Eq. 5.6 each) whose zero frequencies are spread over the
/// band at Chebyshev nodes f_i = f0 (1 + s δ cos((2i − 1)π / (2m))); the spread s ∈ [0, 1.5] is
/// chosen by a scan to minimise the peak V over [f0(1−δ), f0(1+δ)]; m is the smallest count
/// whose best peak is ≤ V_tol. Positive amplitudes (no overshoot of the shaped set-point, the
/// OTG's velocity and acceleration limits are kept), V is the product of the stages' V.
constexpr int kCoarseGrid = 240;
constexpr int kFineGrid = 4800;

std::vector<Impulse> robust_impulses(const ShaperParams& p, int& stages, std::vector<double>& freqs,
                                     double& peak_out) {
  for (int m = 1; m <= p.robust_max_stages; ++m) {
    double best_peak = 1e300;
    std::vector<Impulse> best;
    std::vector<double> best_f;
    constexpr int kSpreads = 75;
    for (int j = 0; j <= kSpreads; ++j) {
      const double s = 1.5 * j / kSpreads;
      std::vector<Impulse> imp{{0, 1.0}};
      std::vector<double> f(static_cast<std::size_t>(m));
      for (int i = 1; i <= m; ++i) {
        f[static_cast<std::size_t>(i - 1)] =
            p.frequency * (1.0 + s * p.robust_band * std::cos((2.0 * i - 1.0) * kPi / (2.0 * m)));
        imp = convolve(imp,
                       zv_impulses(f[static_cast<std::size_t>(i - 1)], p.damping, p.sample_time));
      }
      const double peak =
          band_peak(imp, p.sample_time, p.frequency, p.damping, p.robust_band, kCoarseGrid);
      if (peak < best_peak) {
        best_peak = peak;
        best = imp;
        best_f = f;
      }
    }
    // The scan uses a coarse grid; accept only if a 20× finer grid confirms the bound.
    if (best_peak <= p.robust_tolerance &&
        band_peak(best, p.sample_time, p.frequency, p.damping, p.robust_band, kFineGrid) <=
            p.robust_tolerance) {
      stages = m;
      freqs = best_f;
      peak_out = best_peak;
      return best;
    }
    peak_out = best_peak;
  }
  std::ostringstream s;
  s << "shaper parameter 'robust_band' = " << p.robust_band << " cannot be met: with "
    << p.robust_max_stages << " stages the residual vibration over the band stays at " << peak_out
    << " > robust_tolerance " << p.robust_tolerance
    << " (raise robust_max_stages or robust_tolerance, or narrow the band)";
  throw std::invalid_argument(s.str());
}

}  // namespace

int ShaperDesign::length() const {
  if (!is_fir() || impulses.empty()) return 0;
  return impulses.back().delay;
}

double ShaperDesign::duration() const {
  if (is_fir()) return length() * sample_time;
  const double r = std::sqrt(2.0 * notch.beta - 1.0);
  return std::log(0.02) / std::log(r) * sample_time;
}

std::vector<Impulse> convolve(const std::vector<Impulse>& a, const std::vector<Impulse>& b) {
  std::vector<Impulse> out;
  for (const Impulse& x : a) {
    for (const Impulse& y : b) out.push_back({x.delay + y.delay, x.amplitude * y.amplitude});
  }
  std::sort(out.begin(), out.end(),
            [](const Impulse& l, const Impulse& r) { return l.delay < r.delay; });
  std::vector<Impulse> merged;
  for (const Impulse& i : out) {
    if (!merged.empty() && merged.back().delay == i.delay) {
      merged.back().amplitude += i.amplitude;
    } else {
      merged.push_back(i);
    }
  }
  return merged;
}

double residual_vibration(const std::vector<Impulse>& impulses, double sample_time, double f,
                          double zeta) {
  const double w = 2.0 * kPi * f;
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  const double tn = impulses.empty() ? 0.0 : impulses.back().delay * sample_time;
  double c = 0.0;
  double s = 0.0;
  for (const Impulse& i : impulses) {
    const double t = i.delay * sample_time;
    // e^{−ζω(t_N − t_i)} keeps the terms bounded for long shapers.
    const double e = i.amplitude * std::exp(-zeta * w * (tn - t));
    c += e * std::cos(wd * t);
    s += e * std::sin(wd * t);
  }
  // Relative to the unshaped response at the same instant (not at t_N, see the header).
  return std::hypot(c, s) * std::exp(zeta * w * tn);
}

std::complex<double> frequency_response(const ShaperDesign& d, double f) {
  const double omega = 2.0 * kPi * f * d.sample_time;
  const std::complex<double> z1 = std::polar(1.0, -omega);  // z⁻¹
  if (d.type == ShaperType::kNotch) {
    const double b = d.notch.beta;
    const double c = d.notch.cos_omega;
    // Eq. 5.2 evaluated as 1 − G, G = (1 − β)(1 − z⁻²)/den (exact at DC, no cancellation).
    const std::complex<double> den = 1.0 - 2.0 * b * c * z1 + (2.0 * b - 1.0) * z1 * z1;
    return 1.0 - (1.0 - b) * (1.0 - z1 * z1) / den;
  }
  std::complex<double> h = 0.0;
  for (const Impulse& i : d.impulses) h += i.amplitude * std::polar(1.0, -omega * i.delay);
  return h;
}

FrequencyBand tolerable_band(const ShaperDesign& d, double f0, double zeta, double v_tol) {
  auto ok = [&](double f) {
    return residual_vibration(d.impulses, d.sample_time, f, zeta) <= v_tol * (1.0 + 1e-9);
  };
  FrequencyBand band{f0, f0};
  constexpr double kStep = 1e-4;
  for (double r = 0.0; r <= 0.9 && ok(f0 * (1.0 - r)); r += kStep) band.lo = f0 * (1.0 - r);
  for (double r = 0.0; r <= 0.9 && ok(f0 * (1.0 + r)); r += kStep) band.hi = f0 * (1.0 + r);
  return band;
}

ShaperDesign design_shaper(const ShaperParams& p) {
  validate_shaper_params(p);
  ShaperDesign d;
  d.type = p.type;
  d.sample_time = p.sample_time;
  switch (p.type) {
    case ShaperType::kNone:
      d.impulses = {{0, 1.0}};
      break;
    case ShaperType::kNotch: {
      // Eq. 5.2/5.3 with the corrected Eq. 5.4 (ERRATA): β = 1 / (1 + tan(π Δf / f_s)).
      d.notch.beta = 1.0 / (1.0 + std::tan(kPi * p.notch_bandwidth * p.sample_time));
      d.notch.cos_omega = std::cos(2.0 * kPi * p.frequency * p.sample_time);
      break;
    }
    case ShaperType::kZv:
      d.half_period = half_period_samples(p.frequency, p.damping, p.sample_time);
      d.k = zv_k(p.damping);
      d.impulses = zv_impulses(p.frequency, p.damping, p.sample_time);  // Eq. 5.6
      break;
    case ShaperType::kZvd: {
      const int nd = half_period_samples(p.frequency, p.damping, p.sample_time);
      const double k = zv_k(p.damping);
      const double den = 1.0 + 2.0 * k + k * k;
      d.half_period = nd;
      d.k = k;
      d.impulses = {{0, 1.0 / den}, {nd, 2.0 * k / den}, {2 * nd, k * k / den}};  // Eq. 5.8
      break;
    }
    case ShaperType::kEi: {
      const int nd = half_period_samples(p.frequency, p.damping, p.sample_time);
      const double k = zv_k(p.damping);
      d.half_period = nd;
      d.k = k;
      // Undamped zeros of the EI curve at cos(π f/f0) = −(1−V)/(1+V); search the hump between.
      const double v = p.ei_tolerance;
      const double half_width = 0.9 * (1.0 - std::acos(-(1.0 - v) / (1.0 + v)) / kPi);
      // Bisection on the level parameter so that the hump's peak (with rounded delays and
      // damping) equals V_tol exactly: the hump is the EI's defining property.
      double lo = 0.0;
      double hi = 4.0 * v;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double peak =
            ei_hump(ei_impulses(nd, k, mid), p.sample_time, p.frequency, p.damping, half_width);
        (peak > v ? hi : lo) = mid;
      }
      d.impulses = ei_impulses(nd, k, lo);
      const double hump = ei_hump(d.impulses, p.sample_time, p.frequency, p.damping, half_width);
      if (std::abs(hump - v) > 1e-3 * v) {
        std::ostringstream s;
        s << "shaper parameter 'ei_tolerance' = " << v << " cannot be met with damping "
          << p.damping << " (EI hump " << hump << "); lower the damping or use zvd/robust";
        throw std::invalid_argument(s.str());
      }
      break;
    }
    case ShaperType::kRobust: {
      double peak = 0.0;
      d.impulses = robust_impulses(p, d.stages, d.stage_frequencies, peak);
      break;
    }
  }
  if (d.duration() > p.max_duration) {
    std::ostringstream s;
    s << "shaper '" << to_string(p.type) << "' lasts " << d.duration()
      << " s, longer than max_duration = " << p.max_duration << " s";
    throw std::invalid_argument(s.str());
  }
  return d;
}

}  // namespace dartcatch::motion
