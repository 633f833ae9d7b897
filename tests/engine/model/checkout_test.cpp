// 501 double out (issue 19 item 4): the checkout planner's proposals and a turn's score, bust
// and checkout.

#include "model/checkout.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

namespace dartcatch::model {
namespace {

std::string names(const std::vector<TargetArea>& darts) {
  std::string s;
  for (const TargetArea& a : darts) s += (s.empty() ? "" : " ") + to_string(a);
  return s;
}

int total(const std::vector<TargetArea>& darts) {
  int sum = 0;
  for (const TargetArea& a : darts) sum += score(a);
  return sum;
}

TEST(Checkout, TheIssuesExamplesAndTheClassics) {
  EXPECT_EQ(names(plan_turn(170)), "T20 T20 BULL");
  EXPECT_EQ(names(plan_turn(40)), "D20");
  EXPECT_EQ(names(plan_turn(32)), "D16");
  EXPECT_EQ(names(plan_turn(50)), "BULL");
  EXPECT_EQ(names(plan_turn(100)), "T20 D20");
  EXPECT_EQ(names(plan_turn(3)), "S1 D1");
  EXPECT_EQ(names(plan_turn(501)), "T20 T20 T20");
  // No two darts make 121: trebles to set up, D20 to finish, the highest first dart.
  EXPECT_EQ(names(plan_turn(121)), "T20 T7 D20");
  EXPECT_EQ(names(plan_turn(169)), "T20 T20 T15");  // no finish: the most points, 4 left
}

TEST(Checkout, EveryFinishableScoreIsFinishedWithTheFewestDartsOnADouble) {
  // The scores three darts cannot finish (the "bogey" numbers) and the largest finishes.
  const std::set<int> bogey{159, 162, 163, 165, 166, 168, 169};
  for (int r = 2; r <= 170; ++r) {
    const auto c = checkout(r, 3);
    ASSERT_EQ(c.has_value(), !bogey.contains(r)) << r;
    if (!c) continue;
    EXPECT_EQ(total(*c), r) << r << ": " << names(*c);
    EXPECT_TRUE(is_double_out(c->back())) << r << ": " << names(*c);
    // Fewest darts: one dart for a double or the bull, two up to 110 unless the score needs three.
    const bool one = (r <= 40 && r % 2 == 0) || r == 50;
    if (one) EXPECT_EQ(c->size(), 1u) << r << ": " << names(*c);
    if (!one && c->size() == 3u) EXPECT_FALSE(checkout(r, 2).has_value()) << r;
  }
  for (int r = 171; r <= 501; ++r) EXPECT_FALSE(checkout(r, 3).has_value()) << r;
  EXPECT_FALSE(checkout(99, 2).has_value());  // a two-dart bogey
  EXPECT_FALSE(checkout(41, 1).has_value());
}

TEST(Checkout, AScoringTurnNeverBustsAndFinishesWhenItCan) {
  for (int r = 2; r <= 501; ++r) {
    for (int darts = 1; darts <= 3; ++darts) {
      const std::vector<TargetArea> p = plan_turn(r, darts);
      ASSERT_FALSE(p.empty());
      ASSERT_LE(static_cast<int>(p.size()), darts);
      // Played as planned, the turn never busts: it checks out, or leaves 2 or more.
      int left = r;
      for (const TargetArea& a : p) left -= score(a);
      if (left == 0) {
        EXPECT_TRUE(is_double_out(p.back())) << r << ": " << names(p);
      } else {
        EXPECT_GE(left, 2) << r << ": " << names(p);
        EXPECT_EQ(static_cast<int>(p.size()), darts) << r << ": " << names(p);
      }
    }
  }
  // 169 cannot be finished: the most points, e.g. T20 first.
  EXPECT_EQ(plan_turn(169).front(), (TargetArea{Ring::kTriple, 20}));
}

TEST(Checkout, BadInputIsRefused) {
  EXPECT_THROW((void)plan_turn(1), std::invalid_argument);
  EXPECT_THROW((void)plan_turn(0), std::invalid_argument);
  EXPECT_THROW((void)plan_turn(502), std::invalid_argument);
  EXPECT_THROW((void)plan_turn(40, 0), std::invalid_argument);
  EXPECT_THROW((void)plan_turn(40, 4), std::invalid_argument);
  EXPECT_THROW(Turn(1), std::invalid_argument);
}

TEST(Turn, ScoresBustsAndChecksOut) {
  Turn t(170);
  EXPECT_EQ(t.add({Ring::kTriple, 20}), Turn::State::kInProgress);
  EXPECT_EQ(t.remaining(), 110);
  EXPECT_EQ(names(t.plan()), "T20 BULL");
  EXPECT_EQ(t.add({Ring::kTriple, 20}), Turn::State::kInProgress);
  EXPECT_EQ(t.add({Ring::kBull, 0}), Turn::State::kCheckedOut);
  EXPECT_EQ(t.remaining(), 0);
  EXPECT_EQ(t.scored(), 170);
  EXPECT_TRUE(t.plan().empty());
  EXPECT_THROW((void)t.add({Ring::kTriple, 20}), std::logic_error);

  // A miss re-plans: 40 → S20 leaves 20 → D10.
  Turn m(40);
  EXPECT_EQ(m.add({Ring::kInnerSingle, 20}), Turn::State::kInProgress);
  EXPECT_EQ(names(m.plan()), "D10");
  // Busts: below zero, exactly one, zero without a double; the score goes back.
  Turn b1(40);
  EXPECT_EQ(b1.add({Ring::kTriple, 20}), Turn::State::kBust);
  EXPECT_EQ(b1.remaining(), 40);
  EXPECT_EQ(b1.scored(), 0);
  Turn b2(41);
  EXPECT_EQ(b2.add({Ring::kDouble, 20}), Turn::State::kBust);
  Turn b3(20);
  EXPECT_EQ(b3.add({Ring::kInnerSingle, 20}), Turn::State::kBust);
  Turn b4(60);
  (void)b4.add({Ring::kInnerSingle, 20});
  EXPECT_EQ(b4.add({Ring::kOuterBull, 0}), Turn::State::kInProgress);  // 15 left
  // A miss of the board scores nothing; three darts without a finish end the turn.
  Turn o(501);
  (void)o.add({Ring::kTriple, 20});
  (void)o.add({Ring::kMiss, 0});
  EXPECT_EQ(o.add({Ring::kOffBoard, 0}), Turn::State::kOver);
  EXPECT_EQ(o.remaining(), 441);
  EXPECT_EQ(o.darts_thrown(), 3);
}

}  // namespace
}  // namespace dartcatch::model
