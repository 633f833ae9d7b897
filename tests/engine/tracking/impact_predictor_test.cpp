// Impact prediction (thesis Sect. 6.5, Eq. 6.41–6.48): Heun with N_p = 80 against a converged
// RK4 reference of the same model, the PARAMETERS.md flight check, validity gates, degenerate
// input and real-time safety.

#include "tracking/impact_predictor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "sim/throw_sampling.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::tracking {
namespace {

using sim::release_state;  // the world generator (engine/sim)

using model::DartState;
using model::FlightStage;
constexpr double kDeg = std::numbers::pi / 180.0;

const ImpactPredictor& predictor() {
  static const ImpactPredictor p(test::shipped_config().dart, test::shipped_config().board,
                                 test::shipped_config().impact);
  return p;
}

/// The same predictor without the Sect. 7.4 gates, to predict from the release state.
const ImpactPredictor& ungated() {
  static const ImpactPredictor p = [] {
    ImpactPredictorParams params = test::shipped_config().impact;
    params.gating = {10.0, 0.0};
    return ImpactPredictor(test::shipped_config().dart, test::shipped_config().board, params);
  }();
  return p;
}

/// A throw as PARAMETERS.md describes it ("Throws"): speed, elevation, release point, angle of
/// attack and pitch rate; aimed roughly at the bull.
struct Throw {
  double speed, elevation, z0, y0, x0, heading, aoa_pitch, aoa_yaw, pitch_rate, yaw_rate;
};

DartState release_state(const Throw& t) {
  DartState z;
  const double vh = t.speed * std::cos(t.elevation);
  const double vx = vh * std::sin(t.heading), vz = -vh * std::cos(t.heading);
  const double vy = t.speed * std::sin(t.elevation);
  // Axis along the velocity (Eq. 6.14 with α = 0) plus the angle of attack.
  const double theta = std::atan2(vy, -vz) + t.aoa_pitch;
  const double psi = std::atan2(-vx, -vz) + t.aoa_yaw;
  z << t.x0, t.y0, t.z0, vx, vy, vz, theta, psi, t.pitch_rate, t.yaw_rate * std::cos(theta);
  return z;
}

Throw random_throw(std::mt19937& rng) {
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  Throw t{};
  t.speed = u(5.0, 6.5);
  t.elevation = u(15.0, 25.0) * kDeg;
  t.z0 = u(1.9, 2.1);
  t.y0 = u(-0.1, 0.1);
  t.x0 = u(-0.1, 0.1);
  t.heading = u(-3.0, 3.0) * kDeg;
  t.aoa_pitch = u(-6.0, 6.0) * kDeg;
  t.aoa_yaw = u(-6.0, 6.0) * kDeg;
  t.pitch_rate = u(-10.0, 0.0);
  t.yaw_rate = u(-3.0, 3.0);
  return t;
}

struct Reference {
  Vec2 impact;
  double time;
  DartState state;
  double aoa_min, aoa_max;        // α_x over the flight [rad]
  std::array<DartState, 4> cuts;  // the states where ẑ_D first drops below kCuts
};
constexpr std::array<double, 4> kCuts{1.7, 1.2, 0.6, 0.2};  // [m]
// 40 seeded throws in Release; fewer in Debug/sanitizer builds, where each is ~20× slower.
#ifdef NDEBUG
constexpr int kThrows = 40;
#else
constexpr int kThrows = 12;
#endif
constexpr double kReferenceStep = 50e-6;  // [s]

/// Classical RK4 with step `h` and linear interpolation of the crossing: the "exact" solution of
/// the same event problem (Eq. 6.42). With h = 50 µs its error is below 10 nm (checked below).
Reference reference(const DartState& z0, double h = kReferenceStep) {
  const model::DartModel& m = predictor().model();
  auto f = [&](const DartState& z) { return m.derivative(z, FlightStage::kAirborne); };
  DartState z = z0;
  double t = 0.0, e = predictor().event(z);
  Reference r{};
  r.aoa_min = r.aoa_max = model::DartModel::angles_of_attack(z)[0];
  std::size_t next_cut = 0;
  for (int n = 0; n < 10'000'000; ++n) {
    const DartState k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2),
                    k4 = f(z + h * k3);
    const DartState zn = z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const double en = predictor().event(zn);
    if (en <= 0.0) {
      const double s = en / (en - e);
      r.state = zn - (zn - z) * s;
      r.time = t + h * (1.0 - s);
      r.impact = m.tip(r.state).head<2>();
      return r;
    }
    z = zn;
    e = en;
    t += h;
    while (next_cut < kCuts.size() && z[model::kPosZ] < kCuts[next_cut]) r.cuts[next_cut++] = z;
    const double a = model::DartModel::angles_of_attack(z)[0];
    r.aoa_min = std::min(r.aoa_min, a);
    r.aoa_max = std::max(r.aoa_max, a);
  }
  ADD_FAILURE() << "reference never reached the board";
  return r;
}

/// The state of the reference trajectory once ẑ_D has dropped below `z_cut` (RK4, step h).
DartState state_at_z(const DartState& z0, double z_cut, double h) {
  const model::DartModel& m = predictor().model();
  auto f = [&](const DartState& z) { return m.derivative(z, FlightStage::kAirborne); };
  DartState z = z0;
  while (z[model::kPosZ] > z_cut) {
    const DartState k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2),
                    k4 = f(z + h * k3);
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return z;
}

ImpactInput airborne_input(const DartState& z, const Vec3& switch_position) {
  ImpactInput in;
  in.current_state = z;
  in.current_stage = FlightStage::kAirborne;
  in.switch_position = switch_position;
  return in;
}

TEST(ImpactPredictor, UsesTheShippedParameters) {
  EXPECT_EQ(predictor().params().steps, 80);                   // Table A.3
  EXPECT_DOUBLE_EQ(predictor().params().gating.valid_z, 1.7);  // Sect. 7.4
  EXPECT_DOUBLE_EQ(predictor().params().gating.valid_travel, 0.1);
}

TEST(ImpactPredictor, ReferenceIsConverged) {
  const DartState z0 =
      release_state({5.5, 20 * kDeg, 2.0, 0.0, 0.0, 0.0, 6 * kDeg, -6 * kDeg, -10.0, 3.0});
  const Reference a = reference(z0), b = reference(z0, kReferenceStep / 2);
  EXPECT_LT((a.impact - b.impact).norm(), 1e-8);  // 10 nm: 4 orders below the 0.2 mm bound
  EXPECT_NEAR(a.time, b.time, 1e-9);
}

TEST(ImpactPredictor, HeunWithEightyStepsIsWithinTwoTenthsOfAMillimetre) {
  // PARAMETERS.md throws; the prediction starts at release (the longest horizon, larger than any
  // prediction the gates let through) and at several later points of the flight.
  std::mt19937 rng(20231);
  double worst = 0.0, worst_time = 0.0;
  Throw worst_throw{};
  for (int trial = 0; trial < kThrows; ++trial) {
    const Throw t = random_throw(rng);
    const DartState z0 = release_state(t);
    const Reference ref = reference(z0);
    for (std::size_t c = 0; c <= kCuts.size(); ++c) {
      const bool from_release = c == kCuts.size();
      const DartState zs = from_release ? z0 : ref.cuts[c];
      ImpactOutput out;
      const ImpactStatus st =
          ungated().predict(airborne_input(zs, z0.head<3>() + Vec3(0, 0, 1)), out);
      ASSERT_EQ(st, ImpactStatus::kOk) << to_string(st) << " trial " << trial;
      const double err = (out.new_impact - ref.impact).norm();
      if (err > worst) {
        worst = err;
        worst_throw = t;
      }
      if (from_release) {
        worst_time = std::max(worst_time, std::abs(out.new_time_to_impact - ref.time));
      }
      EXPECT_LT(err, 2e-4) << "trial " << trial << " from z=" << zs[model::kPosZ]
                           << " v=" << t.speed << " elev=" << t.elevation / kDeg
                           << " aoa=" << t.aoa_pitch / kDeg << "," << t.aoa_yaw / kDeg
                           << " rates=" << t.pitch_rate << "," << t.yaw_rate;
      EXPECT_LE(out.steps, predictor().params().max_steps);
    }
  }
  std::printf(
      "[ impact ] Heun N_p=80 vs RK4(50 us): worst impact error %.4f mm, worst time error"
      " %.3f us (from release); worst throw v=%.2f m/s elev=%.1f deg rate=%.1f rad/s\n",
      worst * 1e3, worst_time * 1e6, worst_throw.speed, worst_throw.elevation / kDeg,
      worst_throw.pitch_rate);
}

TEST(ImpactPredictor, DiscretisationErrorIsSecondOrder) {
  // The error the test above bounds is Heun's truncation error: halving T_p divides it by ≈ 4.
  const DartState z0 =
      release_state({6.0, 22 * kDeg, 2.05, 0.05, -0.05, 1 * kDeg, 5 * kDeg, -4 * kDeg, -9.0, 2.0});
  const Reference ref = reference(z0);
  auto error = [&](int steps) {
    ImpactPredictorParams p = ungated().params();
    p.steps = steps;
    p.max_steps = 4 * steps;
    const ImpactPredictor pred(test::shipped_config().dart, test::shipped_config().board, p);
    ImpactOutput out;
    EXPECT_EQ(pred.predict(airborne_input(z0, z0.head<3>() + Vec3(0, 0, 1)), out),
              ImpactStatus::kOk);
    return (out.new_impact - ref.impact).norm();
  };
  const double e20 = error(20), e40 = error(40), e80 = error(80), e160 = error(160);
  std::printf("[ impact ] error vs N_p: 20: %.4f mm, 40: %.4f mm, 80: %.4f mm, 160: %.4f mm\n",
              e20 * 1e3, e40 * 1e3, e80 * 1e3, e160 * 1e3);
  EXPECT_GT(e20, e80);
  EXPECT_NEAR(e20 / e40, 4.0, 1.5);
  EXPECT_NEAR(e40 / e80, 4.0, 1.5);
}

TEST(ImpactPredictor, ReproducesTheParametersFlightCheck) {
  // PARAMETERS.md: 5.5 m/s at 20° from z = 2.0 m flies ≈ 0.38 s, the angle of attack swings
  // within about ±7°, the dart arrives pitched about 20° nose-down. Read with the dart released
  // along its velocity (α = 0) and no pitch rate; the thrower's nominal −5 rad/s is printed too.
  for (double rate : {0.0, -5.0}) {
    const DartState z0 = release_state({5.5, 20 * kDeg, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, rate, 0.0});
    const Reference ref = reference(z0);
    ImpactOutput out;
    ASSERT_EQ(ungated().predict(airborne_input(z0, z0.head<3>() + Vec3(0, 0, 1)), out),
              ImpactStatus::kOk);
    std::printf(
        "[ impact ] 5.5 m/s, 20 deg, z0 = 2.0 m, pitch rate %.0f rad/s: flight %.4f s "
        "(predicted %.4f s), alpha_x in [%.1f, %.1f] deg, pitch at impact %.1f deg, "
        "impact (%.1f, %.1f) mm\n",
        rate, ref.time, out.new_time_to_impact, ref.aoa_min / kDeg, ref.aoa_max / kDeg,
        ref.state[model::kPitch] / kDeg, ref.impact.x() * 1e3, ref.impact.y() * 1e3);
    EXPECT_NEAR(ref.time, 0.38, 0.01);
    EXPECT_NEAR(out.new_time_to_impact, ref.time, 1e-4);
    if (rate == 0.0) {
      EXPECT_LT(std::max(-ref.aoa_min, ref.aoa_max), 8.0 * kDeg);
      EXPECT_NEAR(ref.state[model::kPitch], -20 * kDeg, 1.5 * kDeg);
    } else {
      EXPECT_LT(std::max(-ref.aoa_min, ref.aoa_max), 9.0 * kDeg);
      EXPECT_LT(ref.state[model::kPitch], -10 * kDeg);
    }
  }
}

TEST(ImpactPredictor, TipLandsInTheBoardPlaneAtThePredictedTime) {
  const DartState z0 = release_state({5.8, 18 * kDeg, 2.0, 0.02, 0.0, 0.0, 3 * kDeg, 0.0, -5, 0});
  ImpactOutput out;
  ASSERT_EQ(ungated().predict(airborne_input(z0, z0.head<3>() + Vec3(0, 0, 1)), out),
            ImpactStatus::kOk);
  EXPECT_TRUE(out.valid);
  // Linear interpolation of the state: the tip is within micrometres of the plane.
  EXPECT_NEAR(predictor().model().tip(out.new_impact_state).z(), predictor().surface_z(), 5e-6);
  EXPECT_NEAR(out.flight_time_estimate, predictor().event(z0) / -z0[model::kVelZ], 1e-15);
  EXPECT_GE(out.steps, 78);  // n_p ≈ N_p when v_z is nearly constant
  EXPECT_LE(out.steps, 84);
}

TEST(ImpactPredictor, GatesOfSectionSevenFour) {
  const DartState z0 = release_state({5.5, 20 * kDeg, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, -5.0, 0.0});
  const Vec3 release = z0.head<3>();
  ImpactOutput out;
  // Hand-held: computed (for display) but not valid.
  ImpactInput in = airborne_input(state_at_z(z0, 1.6, 1e-4), release);
  in.current_stage = FlightStage::kHandHeld;
  EXPECT_EQ(predictor().predict(in, out), ImpactStatus::kNotAirborne);
  EXPECT_FALSE(out.valid);
  EXPECT_GT(out.steps, 0);
  // Airborne, below 1.7 m, but the switch was only 5 cm ago.
  in = airborne_input(state_at_z(z0, 1.6, 1e-4), Vec3::Zero());
  in.switch_position = in.current_state.head<3>() + Vec3(0, 0, 0.05);
  EXPECT_EQ(predictor().predict(in, out), ImpactStatus::kTooEarly);
  in.switch_position = in.current_state.head<3>() + Vec3(0, 0, 0.1001);
  EXPECT_EQ(predictor().predict(in, out), ImpactStatus::kOk);
  // Travelled far enough but still above 1.7 m.
  in = airborne_input(state_at_z(z0, 1.75, 1e-4), release + Vec3(0, 0, 1));
  EXPECT_EQ(predictor().predict(in, out), ImpactStatus::kTooEarly);
  in = airborne_input(state_at_z(z0, 1.69, 1e-4), release + Vec3(0, 0, 1));
  EXPECT_EQ(predictor().predict(in, out), ImpactStatus::kOk);
  EXPECT_TRUE(out.valid);
}

TEST(ImpactPredictor, DegenerateInputIsReportedNotPropagated) {
  const DartState z0 = release_state({5.5, 20 * kDeg, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, -5.0, 0.0});
  const Vec3 sw = z0.head<3>() + Vec3(0, 0, 1);
  ImpactOutput out;
  DartState z = z0;
  z[model::kVelZ] = 1.0;  // flying away from the board
  EXPECT_EQ(predictor().predict(airborne_input(z, sw), out), ImpactStatus::kNotApproaching);
  z[model::kVelZ] = -0.1;  // T̂_tot = 15 s
  EXPECT_EQ(predictor().predict(airborne_input(z, sw), out), ImpactStatus::kNotApproaching);
  z = z0;
  z[model::kPosZ] = 0.01;  // tip (l_T = 3 cm ahead) already in the board
  EXPECT_EQ(predictor().predict(airborne_input(z, sw), out), ImpactStatus::kPastBoard);
  z = z0;
  z[model::kPitch] = std::nan("");
  EXPECT_EQ(predictor().predict(airborne_input(z, sw), out), ImpactStatus::kNotFinite);
  EXPECT_FALSE(out.valid);
  EXPECT_TRUE(out.new_impact.allFinite());
  // Strong upward launch: the estimate T̂_tot is far too short, the bound stops the loop.
  ImpactPredictorParams p = test::shipped_config().impact;
  p.max_steps = p.steps;
  const ImpactPredictor tight(test::shipped_config().dart, test::shipped_config().board, p);
  z = release_state({6.0, 70 * kDeg, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(tight.predict(airborne_input(z, sw), out), ImpactStatus::kNoCrossing);
  EXPECT_EQ(out.steps, p.steps);
  EXPECT_FALSE(out.valid);
}

TEST(ImpactPredictor, ConfigRejectsInconsistentSteps) {
  const ImpactGating g{1.7, 0.1};
  EXPECT_NO_THROW(parse_impact_predictor_params(
      ConfigNode::from_string("{steps: 80, max_steps: 160, min_approach_speed: 0.5, "
                              "max_flight_time: 2}",
                              "prediction.yaml"),
      g));
  EXPECT_THROW(parse_impact_predictor_params(
                   ConfigNode::from_string("{steps: 80, max_steps: 40, min_approach_speed: 0.5, "
                                           "max_flight_time: 2}",
                                           "prediction.yaml"),
                   g),
               ConfigError);
  EXPECT_THROW(parse_impact_predictor_params(
                   ConfigNode::from_string("{steps: 80, max_steps: 160, min_approach_speed: 0.5, "
                                           "max_flight_time: 2, n_p: 3}",
                                           "prediction.yaml"),
                   g),
               ConfigError);
}

TEST(ImpactPredictor, PredictionDoesNotAllocate) {
  const DartState z0 = release_state({5.5, 20 * kDeg, 1.65, 0.0, 0.0, 0.0, 2 * kDeg, 0.0, -5, 0});
  const ImpactInput in = airborne_input(z0, z0.head<3>() + Vec3(0, 0, 0.5));
  ImpactOutput out;
  ImpactStatus st{};
  (void)predictor();  // built (config loaded) on first use: not part of a prediction
  test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) st = predictor().predict(in, out);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(st, ImpactStatus::kOk);
}

}  // namespace
}  // namespace dartcatch::tracking
