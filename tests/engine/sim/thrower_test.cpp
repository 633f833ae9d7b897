// The simulator's thrower (issue 5 "Thrower", PARAMETERS.md "Throws"): seeded determinism, the
// release statistics of every profile, the left-hander as the mirror image, the board-coordinate
// convention of the impact (a board point b lands at r + R(φ) b, rotation_planner.hpp), area and
// miss distance, the true dart's deviations from the estimator's model, bad input.

#include "sim/thrower.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"
#include "tracking/rotation_planner.hpp"

namespace dartcatch::sim {
namespace {

#ifdef NDEBUG
constexpr int kStatThrows = 1000;    // the amateur (PARAMETERS.md's numbers)
constexpr int kProfileThrows = 300;  // each other profile
#else
constexpr int kStatThrows = 120;  // Debug / sanitizer builds
constexpr int kProfileThrows = 60;
#endif

constexpr double kDeg = std::numbers::pi / 180.0;
const model::TargetArea kT20{model::Ring::kTriple, 20};

/// Runs a throw to its end with the board held at `pose`, advancing at `rate` [Hz].
void run(SimulatedThrower& th, std::uint64_t seed, const Pose& pose = Pose::Zero(),
         double rate = 8000.0, const model::TargetArea& target = kT20) {
  th.start(seed, 0.0, target);
  for (int k = 1; k < static_cast<int>(6.0 * rate); ++k) {
    th.advance(k / rate, pose);
    if (th.phase() == ThrowPhase::kStuck || th.phase() == ThrowPhase::kMissedBoard) {
      if (k / rate > th.outcome().impact_time + 0.05) break;
    }
  }
}

SimulatedThrower make(std::string_view profile = "amateur") {
  const config::Config& c = test::shipped_config();
  return SimulatedThrower(c.thrower_sim, c.dart, c.board, profile);
}

TEST(Thrower, ProfilesAreListedAndUnknownOnesRefusedByName) {
  const config::Config& c = test::shipped_config();
  const std::vector<std::string> names = SimulatedThrower::profile_names(c.thrower_sim);
  ASSERT_GE(names.size(), 5u);
  EXPECT_EQ(names[0], "amateur");
  for (const char* n : {"amateur", "fast", "pro", "slow", "left_handed", "wild"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  try {
    (void)make("champion");
    FAIL() << "profile 'champion' accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'champion'"), std::string::npos) << what;
    EXPECT_NE(what.find("left_handed"), std::string::npos) << what;
  }
}

TEST(Thrower, AmateurProfileIsThrowGeneratorsThrower) {
  const config::Config& c = test::shipped_config();
  const sim::ThrowerParams& a = c.thrower_sim.find("amateur")->throws;
  EXPECT_EQ(c.thrower.speed, a.speed);
  EXPECT_EQ(c.thrower.aim_sigma, a.aim_sigma);
  EXPECT_EQ(c.thrower.release_z, a.release_z);
}

TEST(Thrower, SameSeedSameThrowOtherSeedOtherThrow) {
  SimulatedThrower a = make(), b = make();
  run(a, 42);
  run(b, 42);
  ASSERT_TRUE(a.outcome().impacted);
  EXPECT_EQ(a.outcome().impact_time, b.outcome().impact_time);
  EXPECT_EQ(a.outcome().tip_world, b.outcome().tip_world);
  EXPECT_EQ(a.markers()[0], b.markers()[0]);
  run(b, 43);
  EXPECT_NE(a.outcome().tip_world, b.outcome().tip_world);
}

TEST(Thrower, ResultDoesNotDependOnHowOftenAdvanceIsCalled) {
  SimulatedThrower a = make(), b = make();
  run(a, 7, Pose::Zero(), 8000.0);
  run(b, 7, Pose::Zero(), 360.0);  // the camera rate
  ASSERT_TRUE(a.outcome().impacted && b.outcome().impacted);
  EXPECT_NEAR(a.outcome().impact_time, b.outcome().impact_time, 1e-12);
  EXPECT_LT((a.outcome().tip_world - b.outcome().tip_world).norm(), 1e-12);
}

TEST(Thrower, PhasesAndMarkersAlongOneThrow) {
  SimulatedThrower th = make();
  EXPECT_EQ(th.phase(), ThrowPhase::kIdle);
  th.start(3, 10.0, kT20);
  EXPECT_EQ(th.phase(), ThrowPhase::kHandHeld);
  const double t_r = th.release_time();
  EXPECT_GT(t_r, 10.5);
  EXPECT_LT(t_r, 11.65);
  th.advance(t_r - 1e-3, Pose::Zero());
  EXPECT_EQ(th.phase(), ThrowPhase::kHandHeld);
  // Markers are h(z) of the true state (Eq. 6.10).
  const config::Config& c = test::shipped_config();
  const model::DartModel m(c.dart);
  const model::MarkerVector y = m.markers(th.true_state());
  EXPECT_EQ(th.markers()[1], Vec3(y.segment<3>(3)));
  th.advance(t_r + 0.01, Pose::Zero());
  EXPECT_EQ(th.phase(), ThrowPhase::kAirborne);
  // Continuity at the release: the hand ends in the release state.
  EXPECT_LT((th.true_state().head<3>() - th.draw().release_state.head<3>()).norm(), 0.08);
  double t = t_r + 0.01;
  while (th.phase() == ThrowPhase::kAirborne && t < t_r + 2.0)
    th.advance(t += 1.0 / 8000, Pose::Zero());
  ASSERT_EQ(th.phase(), ThrowPhase::kStuck);
  EXPECT_NEAR(th.outcome().tip_world.z(), c.board.surface_z, 1e-9);
  EXPECT_NEAR(m.tip(th.true_state()).z(), c.board.surface_z, 1e-9);
  EXPECT_EQ(th.outcome().release_time, t_r);
}

struct ProfileStats {
  double speed_mean = 0, speed_min = 1e9, speed_max = -1e9;
  double elev_mean = 0, elev_min = 1e9, elev_max = -1e9;
  double flight_mean = 0, flight_min = 1e9, flight_max = -1e9;
  double omega1_mean = 0, aim_x_sd = 0, aim_y_sd = 0, aoa_max = 0, x_mean = 0, omega2_mean = 0;
  double aim_error_max = 0;
  int impacted = 0;
};

ProfileStats stats(std::string_view profile, int n) {
  SimulatedThrower th = make(profile);
  ProfileStats s;
  for (int i = 0; i < n; ++i) {
    run(th, 1000 + i, Pose::Zero(), 360.0);  // the result does not depend on the call rate
    const ThrowDraw& d = th.draw();
    const double el = d.elevation;
    // A dart beside the face crosses the board plane too: its flight time is the crossing's.
    const double fl = th.outcome().impact_time - th.outcome().release_time;
    s.aim_error_max = std::max(s.aim_error_max, d.aim_error);
    s.speed_mean += d.speed / n;
    s.speed_min = std::min(s.speed_min, d.speed);
    s.speed_max = std::max(s.speed_max, d.speed);
    s.elev_mean += el / n;
    s.elev_min = std::min(s.elev_min, el);
    s.elev_max = std::max(s.elev_max, el);
    s.flight_mean += fl / n;
    s.flight_min = std::min(s.flight_min, fl);
    s.flight_max = std::max(s.flight_max, fl);
    s.omega1_mean += d.release_state[model::kOmega1] / n;
    s.omega2_mean += d.release_state[model::kOmega2] / n;
    s.x_mean += d.release_state[model::kPosX] / n;
    s.aim_x_sd += d.aim_point.x() * d.aim_point.x() / n;
    s.aim_y_sd += d.aim_point.y() * d.aim_point.y() / n;
    const Vec2 aoa = model::DartModel::angles_of_attack(d.release_state);
    s.aoa_max = std::max(s.aoa_max, aoa.cwiseAbs().maxCoeff());
    s.impacted += th.outcome().impacted ? 1 : 0;
  }
  s.aim_x_sd = std::sqrt(s.aim_x_sd);
  s.aim_y_sd = std::sqrt(s.aim_y_sd);
  return s;
}

std::string describe(const ProfileStats& s) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "speed %.3f [%.3f, %.3f] m/s, elevation %.1f [%.1f, %.1f] deg, flight %.3f "
                "[%.3f, %.3f] s, omega1 %.2f rad/s, aim sd %.4f/%.4f m, |aoa| <= %.1f deg, "
                "x %.4f m, omega2 %.2f, impacted %d, aim error <= %.2g m",
                s.speed_mean, s.speed_min, s.speed_max, s.elev_mean / kDeg, s.elev_min / kDeg,
                s.elev_max / kDeg, s.flight_mean, s.flight_min, s.flight_max, s.omega1_mean,
                s.aim_x_sd, s.aim_y_sd, s.aoa_max / kDeg, s.x_mean, s.omega2_mean, s.impacted,
                s.aim_error_max);
  return buf;
}

/// stats() of a profile over its test's number of throws, computed once per test executable.
const ProfileStats& cached_stats(const std::string& profile) {
  static std::map<std::string, ProfileStats> cache;
  auto it = cache.find(profile);
  if (it == cache.end()) {
    it = cache.emplace(profile, stats(profile, profile == "amateur" ? kStatThrows : kProfileThrows))
             .first;
  }
  return it->second;
}

/// Release statistics of a profile match its parameters; `n` throws, seeds 1000….
void expect_matches_profile(std::string_view name, const ProfileStats& s, int n_throws) {
  const sim::ThrowerParams& p = test::shipped_config().thrower_sim.find(name)->throws;
  SCOPED_TRACE(std::string(name) + ": " + describe(s));
  std::printf("%s (%d throws): %s\n", std::string(name).c_str(), n_throws, describe(s).c_str());
  const double n = n_throws;
  const double width = p.speed[1] - p.speed[0];
  EXPECT_GE(s.speed_min, p.speed[0]);
  EXPECT_LE(s.speed_max, p.speed[1]);
  // Uniform: the mean within 4 standard errors (σ = width/√12).
  EXPECT_NEAR(s.speed_mean, 0.5 * (p.speed[0] + p.speed[1]), 4.0 * width / std::sqrt(12.0 * n));
  const double pr_sd = 2.0 * p.pitch_rate_spread / std::sqrt(12.0);
  EXPECT_NEAR(s.omega1_mean, p.pitch_rate_mean, 4.0 * pr_sd / std::sqrt(n) + 1e-12);
  // The aim point is N(0, σ²) per axis: the sample σ within 4 standard errors (σ/√(2n)).
  EXPECT_NEAR(s.aim_x_sd, p.aim_sigma, 4.0 * p.aim_sigma / std::sqrt(2.0 * n));
  EXPECT_NEAR(s.aim_y_sd, p.aim_sigma, 4.0 * p.aim_sigma / std::sqrt(2.0 * n));
  const ThrowerProfile& prof = *test::shipped_config().thrower_sim.find(name);
  const double sign = prof.left_handed ? -1.0 : 1.0;
  EXPECT_NEAR(s.omega2_mean, sign * prof.yaw_rate_mean,
              4.0 * 2.0 * p.yaw_rate_spread / std::sqrt(12.0 * n) + 1e-12);
  EXPECT_NEAR(s.x_mean, sign * prof.release_x_offset,
              4.0 * 2.0 * p.release_x / std::sqrt(12.0 * n) + 1e-12);
  // The aiming converged for every throw: the estimator's model hits the aim point.
  EXPECT_LT(s.aim_error_max, 1e-4);
  EXPECT_GT(s.elev_min, -10.0 * kDeg);
  EXPECT_LT(s.elev_max, 50.0 * kDeg);
  EXPECT_GT(s.flight_min, 0.2);
  EXPECT_LE(s.aoa_max, p.angle_of_attack + 1e-9);
  EXPECT_GT(s.aoa_max, 0.9 * p.angle_of_attack);
}

TEST(Thrower, AmateurReleaseStatisticsAndFlightTime) {
  const ProfileStats& s = cached_stats("amateur");
  expect_matches_profile("amateur", s, kStatThrows);
  SCOPED_TRACE(describe(s));
  // PARAMETERS.md: launched 15–25° above horizontal, flight ≈ 0.4 s (thesis).
  EXPECT_NEAR(s.elev_mean, 20.0 * kDeg, 3.0 * kDeg);
  EXPECT_NEAR(s.flight_mean, 0.4, 0.04);
  EXPECT_GT(s.flight_min, 0.28);
  EXPECT_LT(s.flight_max, 0.5);
  EXPECT_GE(s.impacted, kStatThrows * 95 / 100);
}

TEST(Thrower, FastIsFlatterAndSlowIsHigherThanAmateur) {
  const ProfileStats &a = cached_stats("amateur"), &f = cached_stats("fast"),
                     &s = cached_stats("slow");
  expect_matches_profile("fast", f, kProfileThrows);
  expect_matches_profile("slow", s, kProfileThrows);
  SCOPED_TRACE("amateur " + describe(a) + "\nfast " + describe(f) + "\nslow " + describe(s));
  EXPECT_LT(f.elev_mean, a.elev_mean - 3.0 * kDeg);
  EXPECT_LT(f.flight_mean, a.flight_mean - 0.05);
  EXPECT_GT(s.elev_mean, a.elev_mean + 3.0 * kDeg);
  EXPECT_GT(s.flight_mean, a.flight_mean + 0.03);
}

TEST(Thrower, ProIsFastFlatAndTight) {
  // PARAMETERS.md "Additions": release 8.0–9.5 m/s, launched 5–15° above horizontal, aim
  // σ ≈ 30 mm, release heights and hand-held phase as the amateur's, launch ≈ 0.07 s, flight
  // ≈ 0.22–0.26 s.
  const ProfileStats &a = cached_stats("amateur"), &p = cached_stats("pro"),
                     &f = cached_stats("fast");
  expect_matches_profile("pro", p, kProfileThrows);
  SCOPED_TRACE("amateur " + describe(a) + "\nfast " + describe(f) + "\npro " + describe(p));
  const ThrowerProfile& prof = *test::shipped_config().thrower_sim.find("pro");
  const ThrowerProfile& am = *test::shipped_config().thrower_sim.find("amateur");
  EXPECT_EQ(prof.throws.speed, Vec2(8.0, 9.5));
  EXPECT_DOUBLE_EQ(prof.throws.aim_sigma, 0.03);
  EXPECT_EQ(prof.throws.release_z, am.throws.release_z);
  EXPECT_EQ(prof.throws.handheld_duration, am.throws.handheld_duration);
  EXPECT_DOUBLE_EQ(prof.throws.launch_duration, 0.07);
  // The elevation is not drawn: the aim solves it. Mean inside 5–15°; a high release aimed low
  // needs less (seeds 1000…1299: 2.4–12.9°, mean 7.6°).
  EXPECT_GT(p.elev_min, 0.0);
  EXPECT_LT(p.elev_max, 15.0 * kDeg);
  EXPECT_GT(p.elev_mean, 5.0 * kDeg);
  EXPECT_LT(p.elev_mean, 15.0 * kDeg);
  EXPECT_GT(p.flight_min, 0.20);
  EXPECT_LT(p.flight_max, 0.28);
  EXPECT_NEAR(p.flight_mean, 0.24, 0.02);
  EXPECT_LT(p.flight_mean, f.flight_mean - 0.02);
  EXPECT_GE(p.impacted, kProfileThrows * 98 / 100);
}

// The envelope's fixed-flight variant (sim::with_flight_time): every throw is released at the
// speed for which the estimator's model flies the requested time; the true dart (±15 % C_f, C_d,
// C_l, axial drag, coupling) lands close to it. Aim, height and spin spread stay the profile's:
// a throw draws the same release point as the profile's throw of that seed.
TEST(Thrower, FixedFlightVariantFliesItsTimeWithTheProfilesSpread) {
  const config::Config& c = test::shipped_config();
  const ThrowerProfile& pro = *c.thrower_sim.find("pro");
  EXPECT_THROW((void)with_flight_time(pro, 0.0), std::invalid_argument);
  for (double flight : {0.18, 0.30, 0.45}) {
    ThrowerSimParams params = c.thrower_sim;
    params.profiles.push_back(with_flight_time(pro, flight));
    EXPECT_EQ(params.profiles.back().name,
              "pro@" + std::to_string(std::lround(flight * 1e3)) + "ms");
    SimulatedThrower fixed(params, c.dart, c.board, params.profiles.back().name);
    SimulatedThrower shipped(params, c.dart, c.board, "pro");
    const model::DartModel nominal(c.dart);
    double t_min = 1e9, t_max = 0.0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      run(fixed, seed);
      run(shipped, seed);
      SCOPED_TRACE("flight " + std::to_string(flight) + " s, seed " + std::to_string(seed));
      ASSERT_TRUE(fixed.outcome().impacted);
      EXPECT_EQ(fixed.draw().sample.position, shipped.draw().sample.position);
      EXPECT_EQ(fixed.draw().aim_point, shipped.draw().aim_point);
      // The estimator's model from this release: the requested flight (1 µs), aimed (0.1 mm).
      model::DartState hit;
      double t = 0.0;
      ASSERT_TRUE(fly_to_board(nominal, fixed.draw().release_state, c.board.surface_z, 2e-3, 3.0,
                               &hit, &t));
      EXPECT_NEAR(t, flight, 2e-6);
      EXPECT_LT(fixed.draw().aim_error, 1e-4);
      const double true_flight = fixed.outcome().impact_time - fixed.release_time();
      t_min = std::min(t_min, true_flight);
      t_max = std::max(t_max, true_flight);
    }
    EXPECT_GT(t_min, 0.93 * flight) << flight;
    EXPECT_LT(t_max, 1.07 * flight) << flight;
  }
  // Shorter flights need faster releases, and a flight no release can produce is NaN.
  ThrowSample s;
  s.position = {0.0, 0.0, 2.0};
  const model::DartModel nominal(c.dart);
  const double z_p = c.board.surface_z;
  EXPECT_GT(speed_for_flight(nominal, s, z_p, 0.2), speed_for_flight(nominal, s, z_p, 0.3));
  EXPECT_TRUE(std::isnan(speed_for_flight(nominal, s, z_p, 1.5)));
  EXPECT_TRUE(std::isnan(speed_for_flight(nominal, s, z_p, 0.0)));
}

TEST(Thrower, WildHasTheLargeSpreads) {
  const ProfileStats& w = cached_stats("wild");
  expect_matches_profile("wild", w, kProfileThrows);
  EXPECT_GE(w.aim_x_sd, 1.5 * test::shipped_config().thrower.aim_sigma);
}

TEST(Thrower, LeftHandedIsTheMirrorImageOfTheAmateur) {
  // Same seed, same draws: the left-hander's throw is the amateur's mirrored in x (the left-handed
  // profile is the amateur's with left_handed: true).
  SimulatedThrower r = make("amateur"), l = make("left_handed");
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    run(r, seed);
    run(l, seed);
    ASSERT_TRUE(r.outcome().impacted && l.outcome().impacted) << "seed " << seed;
    const model::DartState zr = r.draw().release_state, zl = l.draw().release_state;
    for (int i : {model::kPosX, model::kVelX, model::kYaw, model::kOmega2}) {
      EXPECT_NEAR(zl[i], -zr[i], 1e-9) << "seed " << seed << " index " << i;
    }
    for (int i :
         {model::kPosY, model::kPosZ, model::kVelY, model::kVelZ, model::kPitch, model::kOmega1}) {
      EXPECT_NEAR(zl[i], zr[i], 1e-9) << "seed " << seed << " index " << i;
    }
    EXPECT_EQ(l.draw().roll_rate, -r.draw().roll_rate);
    EXPECT_NEAR(l.outcome().tip_world.x(), -r.outcome().tip_world.x(), 1e-9) << "seed " << seed;
    EXPECT_NEAR(l.outcome().tip_world.y(), r.outcome().tip_world.y(), 1e-9) << "seed " << seed;
  }
  // The hand comes from the other side: mean release x and ω₂ change sign.
  const ProfileStats a = stats("amateur", 20), b = stats("left_handed", 20);
  EXPECT_NEAR(b.omega2_mean, -a.omega2_mean, 1e-9);
  EXPECT_NEAR(b.x_mean, -a.x_mean, 1e-9);
  EXPECT_GT(a.omega2_mean, 0.0);
}

TEST(Thrower, ImpactInBoardCoordinatesFollowsTheBoardPose) {
  SimulatedThrower th = make();
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    run(th, seed, Pose::Zero());
    ASSERT_TRUE(th.outcome().impacted) << "seed " << seed;
    const Vec3 tip = th.outcome().tip_world;
    const Vec2 b0 = th.outcome().impact_board;
    EXPECT_LT((b0 - tip.head<2>()).norm(), 1e-12);
    // Board 0.1 m to the right: the same flight lands 0.1 m further left on the board.
    run(th, seed, Pose(0.1, 0.0, 0.0));
    EXPECT_LT((th.outcome().tip_world - tip).norm(), 1e-12) << "seed " << seed;
    EXPECT_NEAR(th.outcome().impact_board.x(), b0.x() - 0.1, 1e-12) << "seed " << seed;
    EXPECT_NEAR(th.outcome().impact_board.y(), b0.y(), 1e-12) << "seed " << seed;
    // Rotated: r + R(φ) b = tip.
    const Pose pose(0.03, -0.02, 0.4);
    run(th, seed, pose);
    const Vec2 b = th.outcome().impact_board;
    const double c = std::cos(pose[2]), s = std::sin(pose[2]);
    const Vec2 back(pose[0] + c * b.x() - s * b.y(), pose[1] + s * b.x() + c * b.y());
    EXPECT_LT((back - tip.head<2>()).norm(), 1e-12) << "seed " << seed;
    EXPECT_EQ(th.outcome().area, model::Dartboard(test::shipped_config().board).area_at(b));
  }
}

TEST(Thrower, BoardPlacedByTheRotationPlannerCatchesTheTrueImpact) {
  // The sign convention end to end: plan the set-point for the (true) impact point with K_φ of
  // prediction.yaml, hold the board there, and the dart lands on the target point.
  const config::Config& c = test::shipped_config();
  const model::Dartboard board(c.board);
  SimulatedThrower th = make();
  for (const model::TargetArea target : {kT20, model::TargetArea{model::Ring::kDouble, 3},
                                         model::TargetArea{model::Ring::kInnerSingle, 11}}) {
    run(th, 21, Pose::Zero(), 8000.0, target);
    tracking::RotationPlanner planner(c.rotation, c.board, c.robot);
    tracking::PlanInput in;
    in.predicted_impact = th.outcome().tip_world.head<2>();
    in.target = target;
    tracking::PlanOutput out;
    const tracking::PlanStatus status = planner.plan(in, out);
    // kRotationClipped still puts the target point exactly onto the impact point.
    ASSERT_TRUE(status == tracking::PlanStatus::kOk ||
                status == tracking::PlanStatus::kRotationClipped)
        << tracking::to_string(status);
    run(th, 21, out.new_set_point, 8000.0, target);
    EXPECT_EQ(th.outcome().area, target) << model::to_string(th.outcome().area);
    EXPECT_LT(th.outcome().miss_distance, 1e-9);
  }
}

TEST(Thrower, AreaAndMissDistanceOfAConstructedThrow) {
  // No spread, no model mismatch: the true dart is the estimator's model and hits the aim point
  // (the bull) to the accuracy of the aiming iteration.
  config::Config c = test::shipped_config();
  ThrowerSimParams p = c.thrower_sim;
  ThrowerProfile& a = p.profiles[0];
  a.throws.release_x = a.throws.release_y = a.throws.aim_sigma = 0.0;
  a.throws.angle_of_attack = a.throws.pitch_rate_spread = a.throws.yaw_rate_spread = 0.0;
  a.release_x_offset = a.yaw_rate_mean = a.roll_rate_mean = a.roll_rate_spread = 0.0;
  p.true_dart.aero_perturbation = p.true_dart.axial_drag = p.true_dart.inertia_ratio = 0.0;
  SimulatedThrower th(p, c.dart, c.board, "amateur");
  run(th, 5, Pose::Zero(), 8000.0, kT20);
  ASSERT_TRUE(th.outcome().impacted);
  EXPECT_LT(th.outcome().impact_board.norm(), 1e-5);
  EXPECT_EQ(th.outcome().area, (model::TargetArea{model::Ring::kBull, 0}));
  const model::Dartboard board(c.board);
  const double r_t20 = board.target_position(kT20).norm();
  EXPECT_NEAR(r_t20, 0.103, 1e-3);  // ERRATA: triple 20 centre r_t = 0.103 m
  EXPECT_NEAR(th.outcome().miss_distance, r_t20, 1e-5);
  // Board moved so that T20's target point sits on the bull's old place: T20, miss ≈ 0.
  const Vec2 t20 = board.target_position(kT20);
  run(th, 5, Pose(-t20.x(), -t20.y(), 0.0), 8000.0, kT20);
  EXPECT_EQ(th.outcome().area, kT20);
  EXPECT_LT(th.outcome().miss_distance, 1e-5);
  // The board 0.3 m aside: the dart passes beside the face and stops at the wall.
  run(th, 5, Pose(0.3, 0.0, 0.0), 8000.0, kT20);
  EXPECT_EQ(th.phase(), ThrowPhase::kMissedBoard);
  EXPECT_FALSE(th.outcome().impacted);
  EXPECT_EQ(th.outcome().area.ring, model::Ring::kOffBoard);
  const model::DartModel m(c.dart);
  EXPECT_NEAR(m.tip(th.true_state()).z(), c.board.surface_z - p.true_dart.wall_depth, 1e-9);
}

TEST(Thrower, StuckDartMovesWithTheBoard) {
  SimulatedThrower th = make();
  run(th, 8);
  ASSERT_EQ(th.phase(), ThrowPhase::kStuck);
  const std::array<Vec3, 3> at_rest = th.markers();
  const Vec3 tip0 = th.outcome().tip_world;
  const Pose pose(0.05, 0.02, 0.3);
  th.advance(th.outcome().impact_time + 1.0, pose);
  const model::DartModel m(test::shipped_config().dart);
  const Vec3 tip = m.tip(th.true_state());
  const double c = std::cos(pose[2]), s = std::sin(pose[2]);
  const Vec2 b = tip0.head<2>();  // board point of the tip (board was at rest)
  EXPECT_LT((tip.head<2>() - Vec2(pose[0] + c * b.x() - s * b.y(), pose[1] + s * b.x() + c * b.y()))
                .norm(),
            1e-9);
  EXPECT_NEAR(tip.z(), tip0.z(), 1e-12);
  // Marker distances are kept (rigid motion).
  const std::array<Vec3, 3> moved = th.markers();
  EXPECT_NEAR((moved[0] - moved[2]).norm(), (at_rest[0] - at_rest[2]).norm(), 1e-12);
}

TEST(Thrower, TrueDartDeviatesFromTheEstimatorsModel) {
  // The release is aimed with the estimator's model; the true dart (perturbed constants, axial
  // drag, spin coupling) lands elsewhere by millimetres to centimetres.
  SimulatedThrower th = make();
  const config::Config& cfg = test::shipped_config();
  double mean = 0.0, worst = 0.0;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    run(th, 500 + i, Pose::Zero(), 360.0);
    const double dev = (th.outcome().tip_world.head<2>() - th.draw().aim_point).norm();
    mean += dev / n;
    worst = std::max(worst, dev);
    const double a = cfg.thrower_sim.true_dart.aero_perturbation;
    EXPECT_LE(std::abs(th.draw().C_f / cfg.dart.C_f - 1.0), a + 1e-12);
    EXPECT_LE(std::abs(th.draw().C_l / cfg.dart.C_l - 1.0), a + 1e-12);
  }
  std::printf("true dart vs aim point over %d amateur throws: mean %.2f mm, worst %.2f mm\n", n,
              1e3 * mean, 1e3 * worst);
  EXPECT_GT(mean, 1e-3) << "mean deviation " << mean;
  EXPECT_LT(worst, 0.08) << "worst deviation " << worst;
}

TEST(Thrower, TrueDerivativeTermsHaveTheDocumentedForm) {
  const config::Config& c = test::shipped_config();
  ThrowerSimParams p = c.thrower_sim;
  p.true_dart.aero_perturbation = 0.0;
  SimulatedThrower th(p, c.dart, c.board, "amateur");
  th.start(1, 0.0, kT20);  // C's of this throw = nominal (no perturbation)
  const model::DartModel m(c.dart);
  SimulatedThrower::TrueState s = SimulatedThrower::TrueState::Zero();
  s.head<10>() << 0.01, 0.02, 1.5, 0.3, 1.0, -5.5, 0.2, -0.05, -3.0, 1.5;
  s[10] = 30.0;
  const SimulatedThrower::TrueState d = th.true_derivative(s);
  const model::DartState f = m.derivative(s.head<10>(), model::FlightStage::kAirborne);
  const Vec3 e = model::DartModel::axis(s.head<10>());
  const double va = e.dot(s.segment<3>(3));
  const double k = p.true_dart.axial_drag, kappa = p.true_dart.inertia_ratio;
  EXPECT_LT((d.segment<3>(3) - (f.segment<3>(3) - k * va * std::abs(va) * e)).norm(), 1e-12);
  EXPECT_NEAR(d[8], f[8] - kappa * 30.0 * s[9], 1e-12);
  EXPECT_NEAR(d[9], f[9] + kappa * 30.0 * s[8], 1e-12);
  EXPECT_EQ(d[10], 0.0);
  // The drag decelerates along the axis; the coupling alone keeps ω₁² + ω₂².
  EXPECT_GT(k, 0.0);
  EXPECT_GT(kappa, 0.0);
  EXPECT_NEAR(s[8] * (d[8] - f[8]) + s[9] * (d[9] - f[9]), 0.0, 1e-12);
}

TEST(Thrower, AdvanceDoesNotAllocate) {
  SimulatedThrower th = make();
  th.start(9, 0.0, kT20);
  double t = 0.0;
  test::AllocationScope scope;
  for (int k = 0; k < 8000 * 3; ++k) th.advance(t += 1.0 / 8000, Pose(0.01, 0.0, 0.05));
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(th.phase(), ThrowPhase::kStuck);
}

}  // namespace
}  // namespace dartcatch::sim
