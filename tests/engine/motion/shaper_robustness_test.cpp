// The numbers of the residual vibration study (thesis Sect. 7.3, Fig. 7.8; docs/input-shaping.md):
// motion times of the 0.1 m move with no shaping, notch and ZV, the modal mass that gives the
// measured 1.58 mm residual (Eq. 7.5), and the robust shaper's band with the true ζ = 0.037.
// Uses the analytic bang-bang + FIR move (identical to the OTG's output to 5e-8 m, checked by
// dartcatch-cli shaper-robustness).

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <utility>
#include <vector>

#include "motion/input_shaper.hpp"
#include "motion/shaper_oscillator.hpp"
#include "support/test_config.hpp"

namespace dartcatch::motion {
namespace {

constexpr double kTs = 1.0 / 8000.0;

std::vector<TrajectoryPoint> shaped_move(ShaperType type) {
  ShaperParams p = test::shipped_config().shaper;
  p.type = type;
  InputShaper s(p);
  const auto move = straight_move(0.1, 2.5, 30.0, 80, kTs, 0.6);
  std::vector<TrajectoryPoint> out;
  for (const auto& q : move) out.push_back(s.step(q));
  return out;
}

/// First time [s] the set-point is within 1 mm of 0.1 m (the thesis reads "reach" off Fig. 7.8).
double reach_time(const std::vector<TrajectoryPoint>& m) {
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (std::abs(m[k].position.x() - 0.1) <= 1e-3) return static_cast<double>(k + 1) * kTs;
  }
  return -1;
}

double residual(const std::vector<TrajectoryPoint>& m, const FrameMode& mode, std::size_t n) {
  FrameOscillator osc(mode);
  for (std::size_t k = 0; k < n; ++k) osc.step(m[std::min(k, m.size() - 1)].acceleration.x(), kTs);
  return osc.amplitude();
}

TEST(ShaperStudy, MotionTimesMatchThesisFig78) {
  const double none = reach_time(shaped_move(ShaperType::kNone));
  const double notch = reach_time(shaped_move(ShaperType::kNotch));
  const double zv = reach_time(shaped_move(ShaperType::kZv));
  std::printf("reach within 1 mm: none %.1f ms, notch %.1f ms, zv %.1f ms\n", 1e3 * none,
              1e3 * notch, 1e3 * zv);
  // Thesis Sect. 7.3: ≈ 110 ms, ≈ 220 ms, ≈ 190 ms ("approximately", read off a plot).
  EXPECT_NEAR(none, 0.110, 0.006);
  EXPECT_NEAR(notch, 0.220, 0.008);
  EXPECT_NEAR(zv, 0.190, 0.006);
  // ZV adds its fixed 83 ms less the part of the first step that already lies within 1 mm.
  EXPECT_NEAR(zv - none, 0.0834, 0.005);
}

TEST(ShaperStudy, ModalMassForThesisResidual) {
  // Eq. 7.5: A = 1.58 mm after the unshaped move. Analytic check: the move's acceleration is
  // +a, −2a, +a steps at 0, t1, 2 t1 (t1 = √(d/a_max)), each spread by the 80-sample FIR into
  // 80 steps c/80 at t + i T_s. A step c at t_j leaves the free oscillation
  // (c/ω²)/√(1−ζ²) e^{−ζω(t−t_j)} cos(ω_d (t−t_j) − ψ), so the envelope at t is
  // (1/ω²)/√(1−ζ²) e^{−ζωt} |Σ_j c_j e^{(ζω + jω_d) t_j}|.
  const auto m = shaped_move(ShaperType::kNone);
  const std::size_t end = 1010;  // the move ends at 125.6 ms = 1005 samples
  const double unit = residual(m, {6.0, 0.037, 1.0}, end);  // m_f = m_EE
  const double w = 2 * std::numbers::pi * 6.0, z = 0.037, wd = w * std::sqrt(1 - z * z);
  const double t1 = std::sqrt(0.1 / 30.0);
  std::complex<double> sum = 0.0;
  for (const auto& [tj, c] : {std::pair{0.0, 30.0}, {t1, -60.0}, {2 * t1, 30.0}}) {
    for (int i = 0; i < 80; ++i) {
      const double t = tj + i * kTs;
      sum += c / 80.0 * std::exp(std::complex<double>(z * w, wd) * t);
    }
  }
  const double analytic =
      std::abs(sum) * std::exp(-z * w * end * kTs) / (w * w * std::sqrt(1 - z * z));
  EXPECT_NEAR(unit, analytic, 0.005 * analytic);
  const double modal_mass = 7.5 * unit / 1.58e-3;
  std::printf("unshaped residual per m_EE/m_f: %.4f m; modal mass for 1.58 mm: %.1f kg\n", unit,
              modal_mass);
  EXPECT_NEAR(modal_mass, 286.0, 4.0);  // not the ≈ 60 kg guessed in PARAMETERS.md
}

TEST(ShaperStudy, RobustShaperHoldsWithTrueDamping) {
  // Designed for ζ = 0.03, ±30 %, V_tol = 5 %; the frame has ζ = 0.037: still ≤ 5 %.
  const auto plain = shaped_move(ShaperType::kNone);
  const auto robust = shaped_move(ShaperType::kRobust);
  double worst = 0.0;
  for (int i = 0; i <= 40; ++i) {
    const double f = 6.0 * (0.7 + 0.6 * i / 40.0);
    const std::size_t n = plain.size();
    worst =
        std::max(worst, residual(robust, {f, 0.037, 1.0}, n) / residual(plain, {f, 0.037, 1.0}, n));
  }
  std::printf("robust: worst residual over +-30 %% with zeta 0.037: %.4f\n", worst);
  EXPECT_LE(worst, 0.05);
}

}  // namespace
}  // namespace dartcatch::motion
