// Dartboard geometry (PARAMETERS.md regulation board, thesis Sect. 6.6 / Fig. 6.9): areas,
// wires, segment edges, board edge, target points (centroids), names and scores.

#include "model/dartboard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::model {
namespace {

const Dartboard& board() {
  static const Dartboard b(test::shipped_config().board);
  return b;
}

constexpr double kDeg = std::numbers::pi / 180.0;

Vec2 polar(double r, double phi) { return Vec2(-r * std::sin(phi), r * std::cos(phi)); }

TEST(Dartboard, TripleTwentyTargetPointMatchesThesis) {
  const TargetPoint t = board().target_point({Ring::kTriple, 20});
  EXPECT_NEAR(t.r, 0.103, 0.0005);  // ERRATA / thesis: r_t = 0.103 m, φ_t = 0
  EXPECT_EQ(t.phi, 0.0);
  // Exact value of the sector centroid formula for 99–107 mm, Δ = 18°.
  const double d = std::numbers::pi / 20.0;
  const double rc = 2.0 / 3.0 * (std::pow(0.107, 3) - std::pow(0.099, 3)) /
                    (0.107 * 0.107 - 0.099 * 0.099) * std::sin(d) / d;
  EXPECT_NEAR(t.r, rc, 1e-15);
  EXPECT_NEAR(t.r, 0.10263, 1e-5);
}

TEST(Dartboard, SegmentOrderIsClockwiseFromTwentyAtTwelveOClock) {
  const double r = 0.05;
  EXPECT_EQ(board().area_at(polar(r, 0.0)), (TargetArea{Ring::kInnerSingle, 20}));
  EXPECT_EQ(board().area_at(polar(r, -18 * kDeg)), (TargetArea{Ring::kInnerSingle, 1}));
  EXPECT_EQ(board().area_at(polar(r, 18 * kDeg)), (TargetArea{Ring::kInnerSingle, 5}));
  EXPECT_EQ(board().area_at(Vec2(r, 0.0)), (TargetArea{Ring::kInnerSingle, 6}));    // 3 o'clock
  EXPECT_EQ(board().area_at(Vec2(0.0, -r)), (TargetArea{Ring::kInnerSingle, 3}));   // 6 o'clock
  EXPECT_EQ(board().area_at(Vec2(-r, 0.0)), (TargetArea{Ring::kInnerSingle, 11}));  // 9 o'clock
  const std::array<int, 20> order{20, 1,  18, 4,  13, 6,  10, 15, 2,  17,
                                  3,  19, 7,  16, 8,  11, 14, 9,  12, 5};
  for (int k = 0; k < 20; ++k) {
    const TargetArea a = board().area_at(polar(0.13, -k * 18 * kDeg));
    EXPECT_EQ(a, (TargetArea{Ring::kOuterSingle, order[static_cast<std::size_t>(k)]})) << k;
    EXPECT_NEAR(
        std::remainder(board().segment_angle(order[static_cast<std::size_t>(k)]) + k * 18 * kDeg,
                       2 * std::numbers::pi),
        0.0, 1e-12);
  }
}

TEST(Dartboard, EveryTargetPointLiesInItsOwnArea) {
  const auto areas = all_target_areas();
  std::set<std::string> names;
  for (const TargetArea& a : areas) {
    ASSERT_TRUE(is_target(a));
    names.insert(to_string(a));
    const Vec2 p = board().target_position(a);
    EXPECT_EQ(board().area_at(p), a) << to_string(a) << " at " << p.transpose();
    const TargetPoint t = board().target_point(a);
    EXPECT_NEAR(p.norm(), t.r, 1e-15);
    EXPECT_GT(t.phi, -std::numbers::pi);
    EXPECT_LE(t.phi, std::numbers::pi);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kNumTargetAreas));
  EXPECT_EQ(board().target_point({Ring::kBull, 0}).r, 0.0);
  // OB: mid-radius of the ring at 12 o'clock (the annulus centroid, the centre, is in the bull).
  EXPECT_NEAR(board().target_point({Ring::kOuterBull, 0}).r, (0.00635 + 0.0159) / 2, 1e-15);
}

TEST(Dartboard, SectorCentroidsAgreeWithNumericalIntegration) {
  // Midpoint-rule integration of r·cos over each sector in local polar coordinates.
  for (Ring ring : {Ring::kInnerSingle, Ring::kTriple, Ring::kOuterSingle, Ring::kDouble}) {
    const auto [r1, r2] = board().ring_radii(ring);
    const int n = 400;
    const double d = 18 * kDeg;
    double area = 0.0, moment = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = r1 + (r2 - r1) * (i + 0.5) / n;
      for (int j = 0; j < n; ++j) {
        const double a = -d / 2 + d * (j + 0.5) / n;
        area += r;
        moment += r * r * std::cos(a);
      }
    }
    EXPECT_NEAR(board().target_point({ring, 7}).r, moment / area, 2e-6 * r2) << int(ring);
  }
}

TEST(Dartboard, WiresSplitRingsAtTheRegulationRadii) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> seg(0, 19);
  const std::array<int, 20> order{20, 1,  18, 4,  13, 6,  10, 15, 2,  17,
                                  3,  19, 7,  16, 8,  11, 14, 9,  12, 5};
  const double eps = 1e-9;  // 1 nm either side of the wire
  struct Wire {
    double r;
    Ring inside, outside;
  };
  const std::array<Wire, 7> wires{{{0.00635, Ring::kBull, Ring::kOuterBull},
                                   {0.0159, Ring::kOuterBull, Ring::kInnerSingle},
                                   {0.099, Ring::kInnerSingle, Ring::kTriple},
                                   {0.107, Ring::kTriple, Ring::kOuterSingle},
                                   {0.162, Ring::kOuterSingle, Ring::kDouble},
                                   {0.170, Ring::kDouble, Ring::kMiss},
                                   {0.2255, Ring::kMiss, Ring::kOffBoard}}};
  auto numbered = [](Ring r) {
    return r != Ring::kBull && r != Ring::kOuterBull && r != Ring::kMiss && r != Ring::kOffBoard;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const int k = seg(rng);
    const int n = order[static_cast<std::size_t>(k)];
    // Anywhere within the segment but 0.5° away from its edges.
    const double phi =
        -k * 18 * kDeg + std::uniform_real_distribution<double>(-8.5, 8.5)(rng) * kDeg;
    for (const Wire& w : wires) {
      const TargetArea in = board().area_at(polar(w.r - eps, phi));
      const TargetArea out = board().area_at(polar(w.r + eps, phi));
      EXPECT_EQ(in, (TargetArea{w.inside, numbered(w.inside) ? n : 0}))
          << "r=" << w.r << " phi=" << phi;
      EXPECT_EQ(out, (TargetArea{w.outside, numbered(w.outside) ? n : 0}))
          << "r=" << w.r << " phi=" << phi;
    }
  }
  EXPECT_EQ(board().area_at(Vec2(0.0, 0.0)), (TargetArea{Ring::kBull, 0}));
  EXPECT_EQ(board().area_at(Vec2(0.0, 0.2255)).ring, Ring::kOffBoard);  // half-open: on the edge
  EXPECT_EQ(board().area_at(Vec2(5.0, -3.0)).ring, Ring::kOffBoard);
  EXPECT_EQ(board().area_at(Vec2(std::nan(""), 0.0)).ring, Ring::kOffBoard);
  EXPECT_EQ(score(board().area_at(Vec2(0.0, 0.2))), 0);
}

TEST(Dartboard, SegmentEdgesSplitNeighbours) {
  const std::array<int, 20> order{20, 1,  18, 4,  13, 6,  10, 15, 2,  17,
                                  3,  19, 7,  16, 8,  11, 14, 9,  12, 5};
  const double eps = 1e-8;  // [rad]: ≤ 2 nm at these radii
  for (int k = 0; k < 20; ++k) {
    // Edge between clockwise index k and k+1 lies at φ = −(k + 1/2)·18°.
    const double edge = -(k + 0.5) * 18 * kDeg;
    const int ccw = order[static_cast<std::size_t>(k)];
    const int cw = order[static_cast<std::size_t>((k + 1) % 20)];
    for (Ring ring : {Ring::kInnerSingle, Ring::kTriple, Ring::kOuterSingle, Ring::kDouble}) {
      const auto [r1, r2] = board().ring_radii(ring);
      const double r = 0.5 * (r1 + r2);
      EXPECT_EQ(board().area_at(polar(r, edge + eps)), (TargetArea{ring, ccw})) << k;
      EXPECT_EQ(board().area_at(polar(r, edge - eps)), (TargetArea{ring, cw})) << k;
    }
  }
  // Bulls ignore segments.
  EXPECT_EQ(board().area_at(polar(0.01, -9 * kDeg)), (TargetArea{Ring::kOuterBull, 0}));
}

TEST(Dartboard, NamesRoundTripAndScores) {
  int total = 0;
  for (const TargetArea& a : all_target_areas()) {
    const std::string name = to_string(a);
    const auto back = parse_target(name);
    ASSERT_TRUE(back.has_value()) << name;
    EXPECT_EQ(*back, a) << name;
    total += score(a);
  }
  EXPECT_EQ(total, (3 + 2 + 1 + 1) * 210 + 25 + 50);
  EXPECT_EQ(score(*parse_target("T20")), 60);
  EXPECT_EQ(score(*parse_target("D16")), 32);
  EXPECT_EQ(score(*parse_target("S5")), 5);
  EXPECT_EQ(score(*parse_target("SO5")), 5);
  EXPECT_EQ(score(*parse_target("OB")), 25);
  EXPECT_EQ(score(*parse_target("BULL")), 50);
  EXPECT_EQ(*parse_target("t20"), (TargetArea{Ring::kTriple, 20}));
  EXPECT_EQ(*parse_target("so13"), (TargetArea{Ring::kOuterSingle, 13}));
  for (const char* bad : {"", "T", "T0", "T21", "T01", "T-1", "T+1", "X5", "SO", "S 5", "D20x",
                          "MISS", "OFF", "25", "B", "T2O"}) {
    EXPECT_FALSE(parse_target(bad).has_value()) << bad;
  }
  EXPECT_EQ(to_string({Ring::kMiss, 0}), "MISS");
  EXPECT_EQ(to_string({Ring::kOffBoard, 0}), "OFF");
  EXPECT_FALSE(is_target({Ring::kTriple, 0}));
  EXPECT_FALSE(is_target({Ring::kTriple, 21}));
  EXPECT_EQ(score({Ring::kDouble, 25}), 0);
}

TEST(Dartboard, ConfigRejectsBadGeometry) {
  const std::string good =
      "surface_z: 0.0\nradii: {inner_bull: 0.00635, outer_bull: 0.0159, triple_inner: 0.099, "
      "triple_outer: 0.107, double_inner: 0.162, double_outer: 0.170, face: 0.2255}\n"
      "segments: [20, 1, 18, 4, 13, 6, 10, 15, 2, 17, 3, 19, 7, 16, 8, 11, 14, 9, 12, 5]\n"
      "markers: []\n";
  const std::string mount = "mount: {offset: [0.0, 0.0], angle: 0.0}\n";
  EXPECT_NO_THROW(parse_board_params(ConfigNode::from_string(good + mount, "board.yaml")));
  std::string s = good + mount;
  s.replace(s.find("triple_outer: 0.107"), 19, "triple_outer: 0.098");
  EXPECT_THROW(parse_board_params(ConfigNode::from_string(s, "board.yaml")), ConfigError);
  s = good + mount;
  s.replace(s.find("[20, 1,"), 7, "[20, 20,");
  EXPECT_THROW(parse_board_params(ConfigNode::from_string(s, "board.yaml")), ConfigError);
  EXPECT_THROW(
      parse_board_params(ConfigNode::from_string(good + mount + "colour: red\n", "board.yaml")),
      ConfigError);
  // The mounting (calibrate board): optional (absent: on the centre — a configuration from
  // before commissioning), read, range-checked, no unknown keys.
  const BoardParams none = parse_board_params(ConfigNode::from_string(good, "board.yaml"));
  EXPECT_EQ(none.mount_offset, Vec2::Zero());
  EXPECT_EQ(none.mount_angle, 0.0);
  const BoardParams m = parse_board_params(ConfigNode::from_string(
      good + "mount: {offset: [0.0012, -0.0009], angle: 0.01}\n", "board.yaml"));
  EXPECT_EQ(m.mount_offset, Vec2(0.0012, -0.0009));
  EXPECT_EQ(m.mount_angle, 0.01);
  for (const char* bad :
       {"mount: {offset: [0.06, 0.0], angle: 0.0}\n", "mount: {offset: [0.0, 0.0], angle: 0.2}\n",
        "mount: {offset: [0.0, 0.0], angle: 0.0, tilt: 0.0}\n", "mount: {angle: 0.0}\n"}) {
    EXPECT_THROW(parse_board_params(ConfigNode::from_string(good + bad, "board.yaml")), ConfigError)
        << bad;
  }
  // Where the board sits on the end effector: (x + R(φ) d, φ + α).
  const Pose b = mounted_board_pose(Pose(0.1, 0.0, std::numbers::pi / 2), Vec2(0.01, 0.0), 0.02);
  EXPECT_NEAR(b.x(), 0.1, 1e-12);
  EXPECT_NEAR(b.y(), 0.01, 1e-12);
  EXPECT_NEAR(b.z(), std::numbers::pi / 2 + 0.02, 1e-12);
}

TEST(Dartboard, LookupsDoNotAllocate) {
  (void)board();  // built (config loaded) on first use: not part of a lookup
  test::AllocationScope scope;
  int sum = 0;
  for (int i = 0; i < 1000; ++i) {
    const TargetArea a = board().area_at(polar(0.0002 * i, 0.37 * i));
    sum += score(a);
    sum += static_cast<int>(board().target_point(a).r * 1000);
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(sum, 0);
}

}  // namespace
}  // namespace dartcatch::model
