// Input shaper design (thesis ch. 5 with ERRATA.md): the thesis's numbers, DC gain, residual
// vibration at and around the design frequency, and the configuration checks.

#include "motion/shaper_design.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "common/config_node.hpp"
#include "motion/shaper_oscillator.hpp"
#include "support/test_config.hpp"

namespace dartcatch::motion {
namespace {

constexpr double kPi = std::numbers::pi;

ShaperParams thesis_params(ShaperType type) {
  ShaperParams p;  // Eq. 7.7 and Sect. 5.2: f0 = 6 Hz, ζ = 0.03, Δf = 10 Hz, f_s = 8 kHz
  p.type = type;
  p.sample_time = 1.0 / 8000.0;
  p.frequency = 6.0;
  p.damping = 0.03;
  p.notch_bandwidth = 10.0;
  return p;
}

double gain(const ShaperDesign& d, double f) { return std::abs(frequency_response(d, f)); }

/// Frequency in [lo, hi] where |H| crosses 1/√2 (bisection; |H| monotone there).
double minus_3db(const ShaperDesign& d, double lo, double hi) {
  const bool rising = gain(d, hi) > gain(d, lo);
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    const bool above = gain(d, mid) > std::sqrt(0.5);
    ((above == rising) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(ShaperDesign, ZvMatchesThesisEq57) {
  const ShaperDesign d = design_shaper(thesis_params(ShaperType::kZv));
  EXPECT_EQ(d.half_period, 667);               // n_d = round(8000 / (2·6·√(1−0.03²)))
  EXPECT_NEAR(d.duration(), 0.083375, 1e-12);  // 83.4 ms, the thesis's "83 ms"
  EXPECT_NEAR(d.k, 0.910, 5e-4);               // K = exp(−0.03π/√(1−0.03²))
  ASSERT_EQ(d.impulses.size(), 2u);
  EXPECT_NEAR(d.impulses[0].amplitude, 1.0 / (1.0 + d.k), 1e-15);  // Eq. 5.6
  EXPECT_EQ(d.impulses[1].delay, 667);
}

TEST(ShaperDesign, ZvdMatchesThesisEq58) {
  const ShaperDesign d = design_shaper(thesis_params(ShaperType::kZvd));
  ASSERT_EQ(d.impulses.size(), 3u);
  EXPECT_EQ(d.impulses[1].delay, 667);
  EXPECT_EQ(d.impulses[2].delay, 2 * 667);
  EXPECT_NEAR(d.duration(), 0.16675, 1e-12);  // 2 n_d = 166.75 ms, the thesis's "167 ms"
  const double k = d.k;
  EXPECT_NEAR(d.impulses[1].amplitude, 2 * k / ((1 + k) * (1 + k)), 1e-15);
}

TEST(ShaperDesign, NotchBandwidthIsDeltaF) {
  const ShaperDesign d = design_shaper(thesis_params(ShaperType::kNotch));
  const double lo = minus_3db(d, 0.01, 6.0);
  const double hi = minus_3db(d, 6.0, 200.0);
  std::printf("notch -3 dB points: %.4f Hz, %.4f Hz (width %.4f Hz)\n", lo, hi, hi - lo);
  EXPECT_NEAR(lo, 2.81, 0.005);   // ERRATA: 2.81 Hz
  EXPECT_NEAR(hi, 12.81, 0.005);  // and 12.81 Hz
  EXPECT_NEAR(hi - lo, 10.0, 0.01);
  EXPECT_LT(gain(d, 6.0), 1e-9);  // the notch itself
  EXPECT_GT(gain(d, 100.0), 0.99);
}

TEST(ShaperDesign, PrintedEq54IsNotANotch) {
  // ERRATA: β = tan(πΔf/f_s) as printed in Eq. 5.4 does not give a 10 Hz wide notch.
  ShaperDesign d = design_shaper(thesis_params(ShaperType::kNotch));
  d.notch.beta = std::tan(kPi * 10.0 / 8000.0);
  EXPECT_GT(std::abs(gain(d, 100.0) - 1.0), 0.5) << "|H(100 Hz)| = " << gain(d, 100.0);
}

TEST(ShaperDesign, DcGainIsOneForAllTypes) {
  for (ShaperType t : {ShaperType::kNone, ShaperType::kNotch, ShaperType::kZv, ShaperType::kZvd,
                       ShaperType::kEi, ShaperType::kRobust}) {
    const ShaperDesign d = design_shaper(thesis_params(t));
    EXPECT_NEAR(std::abs(frequency_response(d, 0.0) - 1.0), 0.0, 4e-16) << to_string(t);
    for (const Impulse& i : d.impulses) EXPECT_GT(i.amplitude, 0.0) << to_string(t);
  }
}

TEST(ShaperDesign, ZvAndZvdCancelTheDesignMode) {
  // Rounding the impulse time to whole samples (|Δt| ≤ T_s/2) leaves V ≤ ω_d T_s / 2.
  const double bound = 2 * kPi * 6.0 * (1.0 / 8000.0) / 2.0;
  for (ShaperType t : {ShaperType::kZv, ShaperType::kZvd}) {
    const ShaperDesign d = design_shaper(thesis_params(t));
    const double v = residual_vibration(d.impulses, d.sample_time, 6.0, 0.03);
    std::printf("%s: V(6 Hz, zeta 0.03) = %.3g (bound %.3g)\n", std::string(to_string(t)).c_str(),
                v, bound);
    EXPECT_LT(v, bound);
  }
}

RC_GTEST_PROP(ShaperDesign, ZvCancelsAnyDesignMode, ()) {
  ShaperParams p = thesis_params(*rc::gen::element(ShaperType::kZv, ShaperType::kZvd));
  p.frequency = *rc::gen::inRange(100, 3000) / 100.0;
  p.damping = *rc::gen::inRange(0, 200) / 1000.0;
  p.max_duration = 5.0;  // a ZVD for 1 Hz lasts ≈ 1 s: the property is cancellation, not length
  const ShaperDesign d = design_shaper(p);
  const double v = residual_vibration(d.impulses, d.sample_time, p.frequency, p.damping);
  RC_LOG() << "f0 " << p.frequency << " zeta " << p.damping << " V " << v;
  RC_ASSERT(v <= 2 * kPi * p.frequency * p.sample_time / 2.0);
}

TEST(ShaperDesign, EiHumpIsVtolAndBandIsWide) {
  const ShaperDesign d = design_shaper(thesis_params(ShaperType::kEi));
  double peak = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const double f = 6.0 * (0.9 + 0.2 * i / 2000.0);
    peak = std::max(peak, residual_vibration(d.impulses, d.sample_time, f, 0.03));
  }
  const FrequencyBand b = tolerable_band(d, 6.0, 0.03, 0.05);
  std::printf("EI: hump %.5f, band V<=5%%: [%.3f, %.3f] Hz = [%.1f%%, +%.1f%%], %d ms\n", peak,
              b.lo, b.hi, 100 * (b.lo / 6 - 1), 100 * (b.hi / 6 - 1),
              static_cast<int>(1000 * d.duration()));
  EXPECT_NEAR(peak, 0.05, 1e-4);
  EXPECT_LT(b.lo, 6.0 * 0.82);  // measured ±19 %, the undamped EI's ±20 %
  EXPECT_GT(b.hi, 6.0 * 1.18);
  const ShaperDesign zvd = design_shaper(thesis_params(ShaperType::kZvd));
  const FrequencyBand bz = tolerable_band(zvd, 6.0, 0.03, 0.05);
  std::printf("ZVD band V<=5%%: [%.3f, %.3f] Hz\n", bz.lo, bz.hi);
  EXPECT_GT(b.hi - b.lo, 1.3 * (bz.hi - bz.lo));  // same length, wider band than ZVD
  EXPECT_EQ(d.length(), zvd.length());
}

RC_GTEST_PROP(ShaperDesign, EiStaysBelowVtolOnItsBand, ()) {
  ShaperParams p = thesis_params(ShaperType::kEi);
  p.frequency = *rc::gen::inRange(200, 2000) / 100.0;
  p.damping = *rc::gen::inRange(0, 100) / 1000.0;
  p.ei_tolerance = *rc::gen::inRange(10, 200) / 1000.0;
  const ShaperDesign d = design_shaper(p);
  const FrequencyBand b = tolerable_band(d, p.frequency, p.damping, p.ei_tolerance);
  RC_LOG() << "f0 " << p.frequency << " zeta " << p.damping << " Vtol " << p.ei_tolerance
           << " band " << b.lo << " " << b.hi;
  // The undamped EI spans ±h with cos(π(1 − h)) = (3V − 1)/(1 + V) (±20 % at 5 %);
  // the damped (ζ ≤ 0.1), sample-rounded design must keep at least 80 % of it on each side
  // (measured ≥ 84 %).
  const double v = p.ei_tolerance;
  const double h = 1.0 - std::acos((3 * v - 1) / (1 + v)) / kPi;
  RC_ASSERT(b.lo <= p.frequency * (1 - 0.8 * h));
  RC_ASSERT(b.hi >= p.frequency * (1 + 0.8 * h));
  for (int i = 0; i <= 500; ++i) {
    const double f = b.lo + (b.hi - b.lo) * i / 500.0;
    RC_ASSERT(residual_vibration(d.impulses, d.sample_time, f, p.damping) <=
              p.ei_tolerance * (1 + 1e-9));
  }
}

TEST(ShaperDesign, EiWithHeavyDampingIsMetOrRejected) {
  for (double zeta : {0.1, 0.2, 0.3, 0.4, 0.5}) {
    ShaperParams p = thesis_params(ShaperType::kEi);
    p.damping = zeta;
    try {
      const ShaperDesign d = design_shaper(p);
      const FrequencyBand b = tolerable_band(d, 6.0, zeta, 0.05);
      std::printf("EI zeta %.1f: band [%.3f, %.3f] Hz\n", zeta, b.lo, b.hi);
      EXPECT_LT(b.lo, 6.0 * 0.95);
      EXPECT_GT(b.hi, 6.0 * 1.05);
    } catch (const std::invalid_argument& e) {
      std::printf("EI zeta %.1f rejected: %s\n", zeta, e.what());
      EXPECT_NE(std::string(e.what()).find("ei_tolerance"), std::string::npos);
    }
  }
}

TEST(ShaperDesign, RobustMeetsItsBand) {
  const ShaperDesign d = design_shaper(thesis_params(ShaperType::kRobust));
  double peak = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    const double f = 6.0 * (0.7 + 0.6 * i / 20000.0);
    peak = std::max(peak, residual_vibration(d.impulses, d.sample_time, f, 0.03));
  }
  std::printf("robust: %d stages, %zu impulses, %.1f ms, peak V over +-30%% = %.4f\n", d.stages,
              d.impulses.size(), 1000 * d.duration(), peak);
  EXPECT_LE(peak, 0.05);
}

RC_GTEST_PROP(ShaperDesign, RobustStaysBelowVtolOverTheBand, ()) {
  ShaperParams p = thesis_params(ShaperType::kRobust);
  p.frequency = *rc::gen::inRange(300, 2000) / 100.0;
  p.damping = *rc::gen::inRange(0, 100) / 1000.0;
  p.robust_tolerance = *rc::gen::inRange(20, 200) / 1000.0;
  p.robust_band = *rc::gen::inRange(5, 40) / 100.0;
  p.max_duration = 5.0;
  RC_LOG() << "f0 " << p.frequency << " zeta " << p.damping << " Vtol " << p.robust_tolerance
           << " band " << p.robust_band;
  ShaperDesign d;
  try {
    d = design_shaper(p);
  } catch (const std::invalid_argument& e) {
    RC_DISCARD("infeasible with 6 stages");
  }
  for (int i = 0; i <= 4000; ++i) {
    const double f = p.frequency * (1 - p.robust_band + 2 * p.robust_band * i / 4000.0);
    RC_ASSERT(residual_vibration(d.impulses, d.sample_time, f, p.damping) <= p.robust_tolerance);
  }
  double sum = 0.0;
  for (const Impulse& i : d.impulses) {
    RC_ASSERT(i.amplitude > 0.0);
    sum += i.amplitude;
  }
  RC_ASSERT(std::abs(sum - 1.0) < 1e-14);
}

TEST(ShaperDesign, ResidualVibrationMatchesOscillatorSimulation) {
  // V of the analysis function equals the simulated residual amplitude ratio (Eq. 5.5 driven by
  // the shaped acceleration of the 0.1 m move), at the design and at detuned frequencies.
  const auto move = straight_move(0.1, 2.5, 30.0, 80, 1.0 / 8000.0, 0.6);
  for (ShaperType t : {ShaperType::kZv, ShaperType::kZvd, ShaperType::kEi, ShaperType::kRobust}) {
    const ShaperDesign d = design_shaper(thesis_params(t));
    for (double f : {4.5, 6.0, 7.5}) {
      FrameOscillator plain({f, 0.037, 1.0});
      FrameOscillator shaped({f, 0.037, 1.0});
      const int n = static_cast<int>(move.size());
      for (int k = 0; k < n + d.length(); ++k) {
        const double a = move[static_cast<std::size_t>(std::min(k, n - 1))].acceleration.x();
        double as = 0.0;
        for (const Impulse& i : d.impulses) {
          const int j = std::min(k - i.delay, n - 1);
          if (j >= 0) as += i.amplitude * move[static_cast<std::size_t>(j)].acceleration.x();
        }
        plain.step(a, 1.0 / 8000.0);
        shaped.step(as, 1.0 / 8000.0);
      }
      // Both amplitudes are read at the same instant: their ratio is V.
      const double ratio = shaped.amplitude() / plain.amplitude();
      const double v = residual_vibration(d.impulses, d.sample_time, f, 0.037);
      EXPECT_NEAR(ratio, v, 1e-6 + 1e-6 * v) << to_string(t) << " at " << f << " Hz";
    }
  }
}

TEST(ShaperParams, ShippedConfigParses) {
  const ShaperParams& p = test::shipped_config().shaper;
  EXPECT_EQ(p.type, ShaperType::kZv);
  EXPECT_DOUBLE_EQ(p.frequency, 6.0);
  EXPECT_DOUBLE_EQ(p.damping, 0.03);
  EXPECT_DOUBLE_EQ(p.sample_time, 1.0 / 8000.0);
  EXPECT_DOUBLE_EQ(p.correction_lead, 0.06);
}

const char* kYaml = R"(
type: zv
frequency: 6.0
damping: 0.03
max_duration: 1.0
deadline_margin: 0.03
notch: {bandwidth: 10.0}
ei: {tolerance: 0.05}
robust: {tolerance: 0.05, band: 0.3, max_stages: 6}
)";

std::string config_error(const std::string& from, const std::string& to) {
  std::string y = kYaml;
  const std::size_t at = y.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  y.replace(at, from.size(), to);
  try {
    (void)parse_shaper_params(ConfigNode::from_string(y, "shaper.yaml"), 1.0 / 8000.0);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ShaperParams, ErrorsNameFileKeyAndRange) {
  EXPECT_NO_THROW((void)parse_shaper_params(ConfigNode::from_string(kYaml, "x"), 1.0 / 8000.0));
  std::string e = config_error("type: zv", "type: zvdd");
  EXPECT_NE(e.find("type"), std::string::npos) << e;
  e = config_error("damping: 0.03", "damping: 0.9");
  EXPECT_NE(e.find("damping"), std::string::npos) << e;
  EXPECT_NE(e.find("0.5"), std::string::npos) << e;
  // correction_lead is optional (absent: −1, every change shaped) and checked when present.
  EXPECT_DOUBLE_EQ(
      parse_shaper_params(ConfigNode::from_string(kYaml, "x"), 1.0 / 8000.0).correction_lead, -1.0);
  e = config_error("deadline_margin: 0.03", "deadline_margin: 0.03\ncorrection_lead: 2");
  EXPECT_NE(e.find("correction_lead"), std::string::npos) << e;
  EXPECT_EQ(config_error("deadline_margin: 0.03", "deadline_margin: 0.03\ncorrection_lead: 0.06"),
            "");
  e = config_error("bandwidth: 10.0", "bandwidth: 0");
  EXPECT_NE(e.find("notch.bandwidth"), std::string::npos) << e;
  e = config_error("band: 0.3", "bandwith: 0.3");
  EXPECT_NE(e.find("band"), std::string::npos) << e;
  // A band that 1 stage cannot cover is a configuration error naming robust_band.
  e = config_error("type: zv", "type: robust");
  EXPECT_EQ(e, "");
  std::string y = kYaml;
  y.replace(y.find("type: zv"), 8, "type: robust");
  y.replace(y.find("max_stages: 6"), 13, "max_stages: 1");
  try {
    (void)parse_shaper_params(ConfigNode::from_string(y, "shaper.yaml"), 1.0 / 8000.0);
    ADD_FAILURE() << "infeasible robust band accepted";
  } catch (const ConfigError& ex) {
    EXPECT_NE(std::string(ex.what()).find("robust_band"), std::string::npos) << ex.what();
  }
}

TEST(ShaperParams, ValidateNamesTheField) {
  ShaperParams p = thesis_params(ShaperType::kZv);
  p.frequency = 0.1;
  try {
    validate_shaper_params(p);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'frequency'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dartcatch::motion
