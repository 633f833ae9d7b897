// Rotation planning (thesis Sect. 6.6, Eq. 6.49–6.50): after moving the board to x_set the target
// point lands on the predicted impact; K_φ extremes; bull special case; r_min hold; workspace
// clipping; invalid input; real-time safety.

#include "tracking/rotation_planner.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::tracking {
namespace {

using model::Ring;
using model::TargetArea;
constexpr double kDeg = std::numbers::pi / 180.0;

/// The equations of Sect. 6.6 with only robot.yaml's workspace as the limit (no catch-specific
/// rotation limit or margin); ShippedCatchLimits checks those.
RotationPlanner planner(double k_phi) {
  RotationPlannerParams p = test::shipped_config().rotation;
  p.k_phi = k_phi;
  p.phi_max = 10.0;
  p.radius_margin = 0.0;
  return RotationPlanner(p, test::shipped_config().board, test::shipped_config().robot);
}

using model::board_to_world;
using model::world_to_board;

Vec2 random_impact(std::mt19937& rng, double radius) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec2 p;
  do p = Vec2(u(rng), u(rng)) * radius;
  while (p.norm() > radius);
  return p;
}

TEST(RotationPlanner, ShippedParametersFollowTableA3) {
  EXPECT_DOUBLE_EQ(test::shipped_config().rotation.k_phi, 0.5);
  EXPECT_GT(test::shipped_config().rotation.r_min, 0.0);
}

TEST(RotationPlanner, TargetPointLandsOnThePredictedImpact) {
  std::mt19937 rng(1234);
  const auto areas = model::all_target_areas();
  std::uniform_int_distribution<std::size_t> pick(0, areas.size() - 1);
  std::uniform_real_distribution<double> k(0.0, 1.0);
  int exact = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const double k_phi = trial % 3 == 0 ? 0.0 : (trial % 3 == 1 ? 1.0 : k(rng));
    RotationPlanner pl = planner(k_phi);
    const PlanInput in{random_impact(rng, 0.12), areas[pick(rng)]};
    PlanOutput out;
    const PlanStatus st = pl.plan(in, out);
    ASSERT_NE(st, PlanStatus::kInvalidInput);
    const Pose& x = out.new_set_point;
    // Never out of range.
    ASSERT_LE(x.head<2>().norm(), test::shipped_config().robot.workspace_radius + 1e-12);
    ASSERT_LE(std::abs(x[2]), test::shipped_config().robot.workspace_phi + 1e-12);
    if (st == PlanStatus::kTranslationClipped) continue;
    ++exact;
    const Vec2 hit = board_to_world(x, pl.board().target_position(in.target));
    ASSERT_LT((hit - in.predicted_impact).norm(), 1e-12)
        << "K=" << k_phi << " target " << model::to_string(in.target) << " impact "
        << in.predicted_impact.transpose() << " x_set " << x.transpose();
    // And the impact point really scores the chosen area on the moved board.
    ASSERT_EQ(pl.board().area_at(world_to_board(x, in.predicted_impact)), in.target)
        << model::to_string(in.target);
  }
  EXPECT_GT(exact, 4000);  // most of these impacts are reachable
}

TEST(RotationPlanner, KPhiZeroIsPureTranslation) {
  std::mt19937 rng(5);
  RotationPlanner pl = planner(0.0);
  for (const TargetArea& a : model::all_target_areas()) {
    const Vec2 rp = random_impact(rng, 0.1);
    PlanOutput out;
    ASSERT_EQ(pl.plan({rp, a}, out), PlanStatus::kOk) << model::to_string(a);
    EXPECT_EQ(out.new_set_point[2], 0.0);
    EXPECT_LT((out.new_set_point.head<2>() - (rp - pl.board().target_position(a))).norm(), 1e-15);
  }
}

TEST(RotationPlanner, KPhiOneTurnsTheTargetToTheImpactAngle) {
  std::mt19937 rng(6);
  RotationPlanner full = planner(1.0), half = planner(0.5);
  for (int trial = 0; trial < 1000; ++trial) {
    // Impacts within ±50° of 12 o'clock and clear of r_min, targets within ±36° of it: the turn
    // K = 1 asks for stays below 86° < phi_max (1.6 rad).
    const double r = std::uniform_real_distribution<double>(0.03, 0.1)(rng);
    const double phi = std::uniform_real_distribution<double>(-50, 50)(rng) * kDeg;
    const Vec2 rp(-r * std::sin(phi), r * std::cos(phi));
    const TargetArea a{Ring::kTriple, std::array{20, 1, 5, 18, 12}[trial % 5]};
    PlanOutput of, oh;
    ASSERT_EQ(full.plan({rp, a}, of), PlanStatus::kOk);
    ASSERT_EQ(half.plan({rp, a}, oh), PlanStatus::kOk);
    const double phi_p = std::atan2(-rp.x(), rp.y());
    EXPECT_NEAR(of.phi_p, phi_p, 1e-15);
    // K = 1: the rotated target sits at the impact's polar angle, the translation is radial.
    const Vec2 t_world = Eigen::Rotation2Dd(of.new_set_point[2]).toRotationMatrix() *
                         full.board().target_position(a);
    EXPECT_NEAR(std::remainder(std::atan2(-t_world.x(), t_world.y()) - phi_p, 2 * std::numbers::pi),
                0.0, 1e-12);
    const Vec2 rs = of.new_set_point.head<2>();
    EXPECT_LT(std::abs(rs.x() * rp.y() - rs.y() * rp.x()), 1e-14);  // r_set ∥ r̂_p
    // K = 0.5: half the rotation (Eq. 6.49a is linear in K_φ).
    EXPECT_NEAR(oh.new_set_point[2], 0.5 * of.new_set_point[2], 1e-15);
  }
}

TEST(RotationPlanner, ThesisExampleTripleTwenty) {
  // T20 (r_t = 0.1026 m, φ_t = 0), impact 8 cm to the right and 3 cm up: φ_p = atan2(−0.08, 0.03).
  RotationPlanner pl = planner(0.5);
  PlanOutput out;
  ASSERT_EQ(pl.plan({Vec2(0.08, 0.03), {Ring::kTriple, 20}}, out), PlanStatus::kOk);
  const double phi_p = std::atan2(-0.08, 0.03);
  EXPECT_NEAR(out.new_set_point[2], 0.5 * phi_p, 1e-15);
  const double r_t = pl.board().target_point({Ring::kTriple, 20}).r;
  EXPECT_NEAR(out.new_set_point[0], 0.08 + r_t * std::sin(0.5 * phi_p), 1e-15);  // Eq. 6.50
  EXPECT_NEAR(out.new_set_point[1], 0.03 - r_t * std::cos(0.5 * phi_p), 1e-15);
}

TEST(RotationPlanner, BullsArePureTranslation) {
  std::mt19937 rng(8);
  RotationPlanner pl = planner(1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 rp = random_impact(rng, 0.15);
    for (Ring ring : {Ring::kBull, Ring::kOuterBull}) {
      PlanOutput out;
      ASSERT_EQ(pl.plan({rp, {ring, 0}}, out), PlanStatus::kOk);
      EXPECT_EQ(out.new_set_point[2], 0.0);
      EXPECT_LT((out.new_set_point.head<2>() - (rp - pl.board().target_position({ring, 0}))).norm(),
                1e-15);
    }
  }
}

TEST(RotationPlanner, HoldsThePolarAngleNearTheCentre) {
  RotationPlanner pl = planner(0.5);
  const double r_min = pl.params().r_min;
  PlanOutput out;
  const TargetArea t20{Ring::kTriple, 20};
  ASSERT_EQ(pl.plan({Vec2(-0.05, 0.05), t20}, out), PlanStatus::kOk);  // φ_p = 45°
  EXPECT_NEAR(out.phi_p, 45 * kDeg, 1e-15);
  ASSERT_EQ(pl.plan({Vec2(0.5 * r_min, -0.3 * r_min), t20}, out), PlanStatus::kOk);
  EXPECT_NEAR(out.phi_p, 45 * kDeg, 1e-15);  // held (Eq. 6.49b)
  EXPECT_NEAR(out.new_set_point[2], 22.5 * kDeg, 1e-15);
  // Still exact: the held angle only changes how the hit is split into rotation and translation.
  EXPECT_LT((board_to_world(out.new_set_point, pl.board().target_position(t20)) -
             Vec2(0.5 * r_min, -0.3 * r_min))
                .norm(),
            1e-15);
  pl.reset();  // φ_p[0] = 0 for the next throw
  ASSERT_EQ(pl.plan({Vec2(0.5 * r_min, 0.0), t20}, out), PlanStatus::kOk);
  EXPECT_EQ(out.phi_p, 0.0);
  ASSERT_EQ(pl.plan({Vec2(1.01 * r_min, 0.0), t20}, out), PlanStatus::kOk);
  EXPECT_NEAR(out.phi_p, -90 * kDeg, 1e-15);
}

TEST(RotationPlanner, TurnsTheShortWayRound) {
  // Impact at φ_p = 170°, target at φ_t = −162° (segment 3 neighbour): wrap(φ_p − φ_t) = −28°.
  RotationPlanner pl = planner(1.0);
  const TargetArea a{Ring::kTriple, 17};
  const double phi_t = pl.board().target_point(a).phi;
  ASSERT_NEAR(phi_t, -162 * kDeg, 1e-12);
  PlanOutput out;
  const Vec2 rp = 0.1 * Vec2(-std::sin(170 * kDeg), std::cos(170 * kDeg));
  ASSERT_EQ(pl.plan({rp, a}, out), PlanStatus::kOk);
  EXPECT_NEAR(out.new_set_point[2], -28 * kDeg, 1e-12);
}

TEST(RotationPlanner, ClipsToTheWorkspaceAndSaysSo) {
  const double phi_max = test::shipped_config().robot.workspace_phi;
  const double radius = test::shipped_config().robot.workspace_radius;
  RotationPlanner pl = planner(1.0);
  PlanOutput out;
  // T3 sits at 6 o'clock (φ_t = 180°); an impact at 12 o'clock asks K=1 for a half turn.
  const TargetArea t3{Ring::kTriple, 3};
  const Vec2 rp(0.0, 0.05);
  ASSERT_EQ(pl.plan({rp, t3}, out), PlanStatus::kRotationClipped);
  EXPECT_TRUE(out.clipped);
  EXPECT_NEAR(std::abs(out.new_set_point[2]), phi_max, 1e-15);
  // The translation was recomputed for the clipped angle: still a hit.
  EXPECT_LT((board_to_world(out.new_set_point, pl.board().target_position(t3)) - rp).norm(), 1e-15);
  // Out of reach: clipped onto the workspace circle, flagged, and the target is missed.
  RotationPlanner pl0 = planner(0.0);
  ASSERT_EQ(pl0.plan({Vec2(0.4, 0.2), {Ring::kBull, 0}}, out), PlanStatus::kTranslationClipped);
  EXPECT_TRUE(out.clipped);
  EXPECT_NEAR(out.new_set_point.head<2>().norm(), radius, 1e-15);
  EXPECT_NEAR(out.new_set_point[1] / out.new_set_point[0], 0.5, 1e-12);  // along the request
  // A random sweep never leaves the workspace, whatever it is asked for.
  std::mt19937 rng(99);
  for (int trial = 0; trial < 2000; ++trial) {
    const auto areas = model::all_target_areas();
    ASSERT_NE(pl.plan({random_impact(rng, 1.0), areas[static_cast<std::size_t>(trial) % 82]}, out),
              PlanStatus::kInvalidInput);
    ASSERT_LE(out.new_set_point.head<2>().norm(), radius * (1 + 1e-15));
    ASSERT_LE(std::abs(out.new_set_point[2]), phi_max);
  }
}

TEST(RotationPlanner, ShippedCatchLimits) {
  const config::Config& c = test::shipped_config();
  ASSERT_LT(c.rotation.phi_max, c.robot.workspace_phi);
  RotationPlannerParams p = c.rotation;
  p.k_phi = 1.0;
  RotationPlanner pl(p, c.board, c.robot);
  PlanOutput out;
  const TargetArea t3{Ring::kTriple, 3};  // 6 o'clock: K=1 asks for a half turn
  ASSERT_EQ(pl.plan({Vec2(0.0, 0.05), t3}, out), PlanStatus::kRotationClipped);
  EXPECT_NEAR(std::abs(out.new_set_point[2]), c.rotation.phi_max, 1e-15);
  ASSERT_EQ(pl.plan({Vec2(0.4, 0.2), {Ring::kBull, 0}}, out), PlanStatus::kTranslationClipped);
  EXPECT_NEAR(out.new_set_point.head<2>().norm(),
              c.robot.workspace_radius - c.rotation.radius_margin, 1e-15);
}

// A double far from a far impact: within phi_max the board would have to leave the workspace (the
// D20 misses of `simulate --target D20`: x_set clipped, the target 7–9 mm short); turned further,
// by as little as reaches, the target point swings towards the impact and is hit exactly.
TEST(RotationPlanner, AFarImpactIsReachedByTurningFurtherUpToPhiReach) {
  const config::Config& c = test::shipped_config();
  ASSERT_GT(c.rotation.phi_reach, c.rotation.phi_max);
  const RotationPlanner shipped(c.rotation, c.board, c.robot);
  RotationPlannerParams no_reach_params = c.rotation;
  no_reach_params.phi_reach = no_reach_params.phi_max;
  const RotationPlanner no_reach(no_reach_params, c.board, c.robot);
  const double radius = c.robot.workspace_radius - c.rotation.radius_margin;
  const TargetArea d20{Ring::kDouble, 20};  // 12 o'clock, 0.166 m out
  PlanOutput out;
  // Low and to the side: within ±30° the board centre would sit 0.30 m out.
  const Vec2 rp(0.14, -0.15);
  RotationPlanner a = no_reach;
  ASSERT_EQ(a.plan({rp, d20}, out), PlanStatus::kTranslationClipped);
  const Vec2 missed = board_to_world(out.new_set_point, a.board().target_position(d20));
  EXPECT_GT((missed - rp).norm(), 1e-3);  // today's miss
  RotationPlanner b = shipped;
  ASSERT_EQ(b.plan({rp, d20}, out), PlanStatus::kRotationExtended);
  EXPECT_GT(std::abs(out.new_set_point[2]), c.rotation.phi_max);
  EXPECT_LE(std::abs(out.new_set_point[2]), c.rotation.phi_reach);
  EXPECT_LE(out.new_set_point.head<2>().norm(), radius);
  EXPECT_NEAR(out.new_set_point.head<2>().norm(), radius, 1e-6);  // as little as reaches
  EXPECT_LT((board_to_world(out.new_set_point, b.board().target_position(d20)) - rp).norm(), 1e-12);
  // Beyond any rotation: the nearest one, clipped onto the circle and said so.
  ASSERT_EQ(b.plan({Vec2(0.0, -0.55), d20}, out), PlanStatus::kTranslationClipped);
  EXPECT_NEAR(out.new_set_point.head<2>().norm(), radius, 1e-12);
  EXPECT_LE(std::abs(out.new_set_point[2]), c.rotation.phi_reach + 1e-15);
  // Random requests: every reach plan is exact and inside both limits; whatever is reachable
  // without it plans as without it.
  std::mt19937 rng(7);
  const auto areas = model::all_target_areas();
  int extended = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const PlanInput in{random_impact(rng, 0.45), areas[static_cast<std::size_t>(trial) % 82]};
    RotationPlanner with = shipped, without = no_reach;
    PlanOutput o1, o2;
    const PlanStatus s1 = with.plan(in, o1), s2 = without.plan(in, o2);
    ASSERT_LE(o1.new_set_point.head<2>().norm(), radius * (1 + 1e-15));
    ASSERT_LE(std::abs(o1.new_set_point[2]), c.rotation.phi_reach + 1e-15);
    if (s2 != PlanStatus::kTranslationClipped) {
      ASSERT_EQ(s1, s2) << trial;
      ASSERT_EQ(o1.new_set_point, o2.new_set_point) << trial;
    } else if (s1 == PlanStatus::kRotationExtended) {
      ++extended;
      ASSERT_LT((board_to_world(o1.new_set_point, with.board().target_position(in.target)) -
                 in.predicted_impact)
                    .norm(),
                1e-12)
          << trial;
    }
  }
  EXPECT_GT(extended, 50);
}

TEST(RotationPlanner, InvalidInputLeavesTheSetPointUnchanged) {
  RotationPlanner pl = planner(0.5);
  PlanOutput out;
  ASSERT_EQ(pl.plan({Vec2(0.02, 0.05), {Ring::kTriple, 20}}, out), PlanStatus::kOk);
  const PlanOutput before = out;
  EXPECT_EQ(pl.plan({Vec2(std::nan(""), 0.0), {Ring::kTriple, 20}}, out),
            PlanStatus::kInvalidInput);
  EXPECT_EQ(pl.plan({Vec2(0.0, INFINITY), {Ring::kTriple, 20}}, out), PlanStatus::kInvalidInput);
  EXPECT_EQ(pl.plan({Vec2(0.02, 0.05), {Ring::kMiss, 0}}, out), PlanStatus::kInvalidInput);
  EXPECT_EQ(pl.plan({Vec2(0.02, 0.05), {Ring::kTriple, 21}}, out), PlanStatus::kInvalidInput);
  EXPECT_EQ(out.new_set_point, before.new_set_point);
  EXPECT_EQ(out.phi_p, before.phi_p);
}

TEST(RotationPlanner, ConfigRangeIsChecked) {
  EXPECT_NO_THROW(parse_rotation_planner_params(ConfigNode::from_string(
      "{k_phi: 0.5, r_min: 0.02, phi_max: 0.5, radius_margin: 0.005, clearance: {margin: 0.004, "
      "edge_margin: 0.002, arrival_pitch: 0.35, rotation_cost: 0.1}}",
      "prediction.yaml")));
  EXPECT_THROW(
      parse_rotation_planner_params(ConfigNode::from_string(
          "{k_phi: 1.5, r_min: 0.02, phi_max: 0.5, radius_margin: 0.005}", "prediction.yaml")),
      ConfigError);
  EXPECT_THROW(parse_rotation_planner_params(
                   ConfigNode::from_string("{k_phi: 0.5, rmin: 0.02}", "prediction.yaml")),
               ConfigError);
  // phi_reach is optional (default: phi_max, no reach) and may not be below phi_max.
  const std::string base =
      "k_phi: 0.5, r_min: 0.02, phi_max: 0.5, radius_margin: 0.005, clearance: {margin: 0.004, "
      "edge_margin: 0.002, arrival_pitch: 0.35, rotation_cost: 0.1}";
  EXPECT_EQ(
      parse_rotation_planner_params(ConfigNode::from_string("{" + base + "}", "p.yaml")).phi_reach,
      0.5);
  try {
    (void)parse_rotation_planner_params(
        ConfigNode::from_string("{" + base + ", phi_reach: 0.4}", "prediction.yaml"));
    ADD_FAILURE() << "phi_reach below phi_max accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("phi_reach"), std::string::npos) << e.what();
  }
  // turn_phi is optional (default: phi_max, the turns of before) and within [0, 3.2] rad.
  EXPECT_EQ(
      parse_rotation_planner_params(ConfigNode::from_string("{" + base + "}", "p.yaml")).turn_phi,
      0.5);
  EXPECT_EQ(parse_rotation_planner_params(
                ConfigNode::from_string("{" + base + ", turn_phi: 1.57}", "p.yaml"))
                .turn_phi,
            1.57);
  EXPECT_THROW((void)parse_rotation_planner_params(
                   ConfigNode::from_string("{" + base + ", turn_phi: -0.1}", "p.yaml")),
               ConfigError);
}

TEST(RotationPlanner, AimOffsetMovesThePointPutOntoTheImpact) {
  // rotation.aim_offset (board coordinates): the board point target + offset lands on the
  // impact, for a sector area (with rotation) and for the bull (pure translation).
  RotationPlannerParams p = test::shipped_config().rotation;
  p.aim_offset = Vec2(0.0012, -0.0007);
  RotationPlanner pl(p, test::shipped_config().board, test::shipped_config().robot);
  for (const TargetArea area :
       {TargetArea{Ring::kTriple, 20}, TargetArea{Ring::kDouble, 11}, TargetArea{Ring::kBull, 0}}) {
    PlanOutput out;
    const Vec2 impact(0.03, 0.08);
    const PlanStatus st = pl.plan({impact, area}, out);
    ASSERT_TRUE(st == PlanStatus::kOk || st == PlanStatus::kRotationClipped)  // both exact
        << model::to_string(area);
    const Vec2 aimed = pl.board().target_position(area) + p.aim_offset;
    EXPECT_LT((board_to_world(out.new_set_point, aimed) - impact).norm(), 1e-12)
        << model::to_string(area);
    // The target point itself lands off the impact by the offset (rotated with the board).
    EXPECT_NEAR(
        (world_to_board(out.new_set_point, impact) - pl.board().target_position(area)).norm(),
        p.aim_offset.norm(), 1e-12);
  }
  // Read from the file, optional, range checked.
  const std::string clearance =
      "clearance: {margin: 0.004, edge_margin: 0.002, arrival_pitch: 0.35, rotation_cost: 0.1}";
  EXPECT_EQ(parse_rotation_planner_params(
                ConfigNode::from_string("{k_phi: 0.5, r_min: 0.02, phi_max: 0.5, "
                                        "radius_margin: 0.005, aim_offset: [0.001, -0.002], " +
                                            clearance + "}",
                                        "prediction.yaml"))
                .aim_offset,
            Vec2(0.001, -0.002));
  EXPECT_THROW(parse_rotation_planner_params(
                   ConfigNode::from_string("{k_phi: 0.5, r_min: 0.02, phi_max: 0.5, "
                                           "radius_margin: 0.005, aim_offset: [0.02, 0], " +
                                               clearance + "}",
                                           "prediction.yaml")),
               ConfigError);
}

TEST(RotationPlanner, PlanningDoesNotAllocate) {
  RotationPlanner pl = planner(0.5);
  PlanOutput out;
  PlanStatus st{};
  test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) st = pl.plan({Vec2(0.0001 * i, 0.05), {Ring::kDouble, 7}}, out);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(st, PlanStatus::kOk);
}

}  // namespace
}  // namespace dartcatch::tracking

namespace dartcatch::tracking {
namespace {

/// The shipped planner with the dart's body.
RotationPlanner shipped_planner() {
  const config::Config& c = test::shipped_config();
  return RotationPlanner(c.rotation, c.board, c.robot, c.dart.body);
}

/// A dart `down` [rad] nose-down, its tip on board point b.
model::DartPose dart_at(const Vec2& b, double down) {
  return {Vec3(b.x(), b.y(), 0.0), Vec3(0.0, std::sin(down), std::cos(down))};
}

/// The incoming dart's gap to the stuck ones as the board places it (independent of the planner:
/// its tip on out.target_point, its axis turned by −φ_set into board coordinates).
double gap_of(const PlanInput& in, const PlanOutput& out, const model::DartBody& body) {
  const double phi = out.new_set_point.z();
  const Eigen::Matrix3d to_board = Eigen::AngleAxisd(-phi, Eigen::Vector3d::UnitZ()).matrix();
  const model::DartPose incoming{Vec3(out.target_point.x(), out.target_point.y(), 0.0),
                                 to_board * in.incoming_axis};
  double gap = 1e9;
  for (int i = 0; i < in.stuck_count; ++i) {
    gap =
        std::min(gap, model::clearance(incoming, in.stuck[static_cast<std::size_t>(i)], body).gap);
  }
  return gap;
}

// A dart in T20 where a turn's first dart goes (RotationPlanner::set_turn: the area's right-hand
// edge, the board turned by +phi_max, so its flights lean to the right): aimed there as always,
// the incoming dart would meet it. The planner picks another point of T20 and a board rotation
// whose path clears it by the margin, and the board still puts that point on the impact.
TEST(RotationPlannerClearance, ThePathClearsAStuckDartWithTheMargin) {
  const config::Config& c = test::shipped_config();
  const model::Dartboard board(c.board);
  const TargetArea t20{Ring::kTriple, 20};
  std::mt19937 rng(19);
  for (int trial = 0; trial < 40; ++trial) {
    RotationPlanner pl = shipped_planner();
    const double down = (15.0 + 10.0 * std::uniform_real_distribution<double>(0, 1)(rng)) * kDeg;
    PlanInput in{random_impact(rng, 0.1), t20};
    const double lean = c.rotation.phi_max;
    model::DartPose first = dart_at(Vec2(0.0144, 0.104), 20.0 * kDeg);
    first.axis = Eigen::AngleAxisd(-lean, Eigen::Vector3d::UnitZ()).matrix() * first.axis;
    in.stuck[0] = first;
    in.stuck_count = 1;
    PlanInput at_first = in;
    in.incoming_axis = Vec3(0.0, std::sin(down), std::cos(down));
    in.incoming_velocity = -5.5 * in.incoming_axis;
    // Aimed where the stuck dart is, the board turned as it was: the bodies meet.
    PlanOutput plain;
    plain.target_point = first.tip.head<2>();
    plain.new_set_point = Pose(0.0, 0.0, lean);
    at_first.incoming_axis = Vec3(0.0, std::sin(20.0 * kDeg), std::cos(20.0 * kDeg));
    ASSERT_LT(gap_of(at_first, plain, c.dart.body), 0.0) << "trial " << trial;

    PlanOutput out;
    (void)pl.plan(in, out);
    EXPECT_FALSE(out.blocked) << "trial " << trial;
    EXPECT_EQ(board.area_at(out.target_point), t20) << "trial " << trial;
    EXPECT_GE(gap_of(in, out, c.dart.body), c.rotation.clearance.margin - 1e-9)
        << "trial " << trial;
    EXPECT_GE(out.gap, c.rotation.clearance.margin) << "trial " << trial;
    // The chosen point lands on the predicted impact.
    EXPECT_LT((board_to_world(out.new_set_point, out.target_point) - in.predicted_impact).norm(),
              1e-9);
    EXPECT_LE(std::abs(out.new_set_point.z()), c.rotation.phi_max + 1e-12);
    EXPECT_TRUE(pl.area_free(in)) << "trial " << trial;
  }
}

// A dart in the bull's centre leaves no room for a second barrel in the bull (12.7 mm across):
// the planner says so before the throw (area_free) and in the plan (blocked), and puts the
// nearest free point beside the bull on the impact.
TEST(RotationPlannerClearance, NoFreePointInTheAreaIsSaidAndTheNearestFreePointTaken) {
  const config::Config& c = test::shipped_config();
  const model::Dartboard board(c.board);
  const TargetArea bull{Ring::kBull, 0};
  RotationPlanner pl = shipped_planner();
  PlanInput in{Vec2(0.03, -0.02), bull};
  in.stuck[0] = dart_at(Vec2::Zero(), 20.0 * kDeg);
  in.stuck_count = 1;
  in.incoming_axis = Vec3(0.0, std::sin(20.0 * kDeg), std::cos(20.0 * kDeg));
  in.incoming_velocity = -5.5 * in.incoming_axis;
  EXPECT_FALSE(pl.area_free(in));
  PlanOutput out;
  (void)pl.plan(in, out);
  EXPECT_TRUE(out.blocked);
  EXPECT_NE(board.area_at(out.target_point), bull);
  EXPECT_GE(gap_of(in, out, c.dart.body), c.rotation.clearance.margin - 1e-9);
  EXPECT_LT(out.target_point.norm(), 0.045) << "the nearest free point, not anywhere";
  EXPECT_LT((board_to_world(out.new_set_point, out.target_point) - in.predicted_impact).norm(),
            1e-9);
  // The same stuck dart leaves T20 free.
  in.target = TargetArea{Ring::kTriple, 20};
  EXPECT_TRUE(pl.area_free(in));
}

/// A turn of three darts, each arriving `down` nose-down at `impact`, planned as the catch loop
/// does: each caught dart stuck where the plan put it, at the angle it arrived (board
/// coordinates). Returns the three plans.
std::array<PlanOutput, 3> plan_turn(RotationPlanner& pl, double down, const Vec2& impact) {
  std::array<PlanOutput, 3> outs{};
  PlanInput in{impact, TargetArea{Ring::kTriple, 20}};
  in.incoming_axis = Vec3(0.0, std::sin(down), std::cos(down));
  in.incoming_velocity = -5.5 * in.incoming_axis;
  pl.set_turn(true);
  const config::Config& c = test::shipped_config();
  for (int k = 0; k < 3; ++k) {
    pl.reset();
    // Where the control stage has the board wait for it (ControlStage: turn_wait_phi).
    pl.set_wait_phi(turn_wait_phi(pl.params(), c.robot.workspace_phi, k));
    PlanOutput& out = outs[static_cast<std::size_t>(k)];
    (void)pl.plan(in, out);
    const double phi = out.new_set_point.z();
    in.stuck[static_cast<std::size_t>(k)] = {
        Vec3(out.target_point.x(), out.target_point.y(), 0.0),
        Eigen::AngleAxisd(-phi, Eigen::Vector3d::UnitZ()).matrix() * in.incoming_axis};
    in.stuck_count = k + 1;
  }
  return outs;
}

// A turn (issue 19): the board waits for the first dart turned by +turn_phi, for the second by
// −turn_phi and for the third at 0 (turn_wait_phi), and each catch keeps that rotation. When
// the third dart comes, the first two darts' flights lean sideways, away from its own: three
// darts arriving 15° nose-down fit into T20, each path clear of the others by the margin
// (checked on the planned poses with model::clearance, not the planner's numbers). With the
// board turned only ±phi_max between darts (turn_phi = phi_max) the third finds no free point.
TEST(RotationPlannerTurn, ThreeDartsFitIntoT20WithTheBoardTurnedApartBetweenThem) {
  const config::Config& c = test::shipped_config();
  const model::Dartboard board(c.board);
  const TargetArea t20{Ring::kTriple, 20};
  const double turn = std::min(c.rotation.turn_phi, c.robot.workspace_phi);
  ASSERT_GT(turn, 1.5);
  EXPECT_DOUBLE_EQ(turn_wait_phi(c.rotation, c.robot.workspace_phi, 0), turn);
  EXPECT_DOUBLE_EQ(turn_wait_phi(c.rotation, c.robot.workspace_phi, 1), -turn);
  EXPECT_DOUBLE_EQ(turn_wait_phi(c.rotation, c.robot.workspace_phi, 2), 0.0);
  for (const Vec2 impact : {Vec2(0.02, -0.03), Vec2(-0.07, 0.05), Vec2(0.0, 0.0)}) {
    RotationPlanner pl = shipped_planner();
    pl.set_wait_phi(1.0);
    EXPECT_EQ(pl.wait_phi(), 0.0) << "outside a turn the board waits at home";
    const std::array<PlanOutput, 3> outs = plan_turn(pl, 15.0 * kDeg, impact);
    EXPECT_NEAR(outs[0].new_set_point.z(), turn, 1e-12);
    EXPECT_LE(outs[1].new_set_point.z(), -turn + c.rotation.phi_max + 1e-12);
    EXPECT_LE(std::abs(outs[2].new_set_point.z()), c.rotation.phi_max + 1e-12);
    PlanInput in{impact, t20};
    in.incoming_axis = Vec3(0.0, std::sin(15.0 * kDeg), std::cos(15.0 * kDeg));
    for (int k = 0; k < 3; ++k) {
      const PlanOutput& out = outs[static_cast<std::size_t>(k)];
      EXPECT_FALSE(out.blocked) << "dart " << k + 1;
      EXPECT_EQ(board.area_at(out.target_point), t20) << "dart " << k + 1;
      EXPECT_LT((board_to_world(out.new_set_point, out.target_point) - impact).norm(), 1e-9);
    }
    // The second dart against the first, the third against both, each as the board placed it.
    for (int k = 1; k < 3; ++k) {
      PlanInput at = in;
      at.stuck_count = k;
      for (int j = 0; j < k; ++j) {
        const PlanOutput& o = outs[static_cast<std::size_t>(j)];
        at.stuck[static_cast<std::size_t>(j)] = {
            Vec3(o.target_point.x(), o.target_point.y(), 0.0),
            Eigen::AngleAxisd(-o.new_set_point.z(), Eigen::Vector3d::UnitZ()).matrix() *
                in.incoming_axis};
      }
      EXPECT_GE(gap_of(at, outs[static_cast<std::size_t>(k)], c.dart.body),
                c.rotation.clearance.margin - 1e-9)
          << "dart " << k + 1;
    }
  }
  // The turns of before: the board turned ±phi_max between darts leaves no room for a third.
  RotationPlannerParams narrow = c.rotation;
  narrow.turn_phi = narrow.phi_max;
  RotationPlanner pl(narrow, c.board, c.robot, c.dart.body);
  EXPECT_TRUE(plan_turn(pl, 15.0 * kDeg, Vec2(0.02, -0.03))[2].blocked);
}

TEST(RotationPlannerClearance, PlanningAroundStuckDartsDoesNotAllocate) {
  RotationPlanner pl = shipped_planner();
  const model::Dartboard board(test::shipped_config().board);
  PlanInput in{Vec2(0.05, 0.02), TargetArea{Ring::kTriple, 20}};
  in.stuck[0] = dart_at(board.target_position(in.target), 0.3);
  in.stuck[1] = dart_at(Vec2(0.01, 0.1), 0.2);
  in.stuck_count = 2;
  in.incoming_axis = Vec3(0.0, 0.3, 0.95).normalized();
  PlanOutput out;
  test::AllocationScope scope;
  for (int i = 0; i < 20; ++i) (void)pl.plan(in, out);
  (void)pl.area_free(in);
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace dartcatch::tracking
