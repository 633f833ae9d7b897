#include "model/checkout.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <tuple>

namespace dartcatch::model {
namespace {

/// The 62 areas a dart can score with (both singles of a number score alike: the inner one).
std::vector<TargetArea> scoring_areas() {
  std::vector<TargetArea> v;
  for (int n = 20; n >= 1; --n) {
    v.push_back({Ring::kTriple, n});
    v.push_back({Ring::kInnerSingle, n});
    v.push_back({Ring::kDouble, n});
  }
  v.push_back({Ring::kBull, 0});
  v.push_back({Ring::kOuterBull, 0});
  return v;
}

const std::vector<TargetArea>& areas() {
  static const std::vector<TargetArea> a = scoring_areas();
  return a;
}

/// A set-up dart's ring: trebles first (a miss into the single still leaves a finish).
int setup_cost(const TargetArea& a) {
  switch (a.ring) {
    case Ring::kTriple:
      return 0;
    case Ring::kInnerSingle:
    case Ring::kOuterSingle:
      return 1;
    case Ring::kOuterBull:
    case Ring::kBull:
      return 2;
    default:
      return 3;  // a double as a set-up dart
  }
}

/// The finishing double's rank: the doubles that halve well after a miss into the single first.
int double_rank(const TargetArea& a) {
  static constexpr std::array<int, 10> kPreferred{20, 16, 8, 12, 10, 18, 4, 6, 14, 2};
  if (a.ring == Ring::kBull) return static_cast<int>(kPreferred.size());
  for (std::size_t i = 0; i < kPreferred.size(); ++i) {
    if (kPreferred[i] == a.number) return static_cast<int>(i);
  }
  return static_cast<int>(kPreferred.size()) + 1 + (20 - a.number);  // the odd doubles
}

void check_range(int remaining, int darts) {
  if (remaining < 2 || remaining > kGameStart) {
    throw std::invalid_argument("checkout: remaining score " + std::to_string(remaining) +
                                " is outside 2…501");
  }
  if (darts < 1 || darts > kDartsPerTurn) {
    throw std::invalid_argument("checkout: " + std::to_string(darts) + " darts left, expected 1…3");
  }
}

}  // namespace

bool is_double_out(const TargetArea& a) {
  return (a.ring == Ring::kDouble && a.number >= 1 && a.number <= kNumSegments) ||
         a.ring == Ring::kBull;
}

std::optional<std::vector<TargetArea>> checkout(int remaining, int darts) {
  check_range(remaining, darts);
  // The fewest darts; then set-up rings, the finishing double, the higher first and second dart.
  using Cost = std::tuple<int, int, int, int, int>;
  std::optional<Cost> best_cost;
  std::vector<TargetArea> best;
  auto consider = [&](const std::vector<TargetArea>& darts_of_turn) {
    const TargetArea& last = darts_of_turn.back();
    int setup = 0;
    for (std::size_t i = 0; i + 1 < darts_of_turn.size(); ++i)
      setup += setup_cost(darts_of_turn[i]);
    const int first = darts_of_turn.size() > 1 ? score(darts_of_turn[0]) : 0;
    const int second = darts_of_turn.size() > 2 ? score(darts_of_turn[1]) : 0;
    const Cost c{static_cast<int>(darts_of_turn.size()), setup, double_rank(last), -first, -second};
    if (!best_cost || c < *best_cost) {
      best_cost = c;
      best = darts_of_turn;
    }
  };
  // The fewest darts first: a longer finish is searched only when no shorter one exists.
  for (const TargetArea& d : areas()) {
    if (is_double_out(d) && score(d) == remaining) consider({d});
  }
  for (int k = 2; k <= darts && !best_cost; ++k) {
    for (const TargetArea& d : areas()) {
      if (!is_double_out(d)) continue;
      for (const TargetArea& a : areas()) {
        if (k == 2) {
          if (score(a) + score(d) == remaining) consider({a, d});
          continue;
        }
        for (const TargetArea& b : areas()) {
          if (score(a) + score(b) + score(d) == remaining) consider({a, b, d});
        }
      }
    }
  }
  if (!best_cost) return std::nullopt;
  return best;
}

std::vector<TargetArea> plan_turn(int remaining, int darts) {
  check_range(remaining, darts);
  if (auto c = checkout(remaining, darts)) return *c;
  // A scoring dart: the most points that leave at least 2 (trebles first among equal scores),
  // then the rest of the turn planned from there.
  TargetArea pick{Ring::kInnerSingle, 1};
  for (const TargetArea& a : areas()) {
    const int left = remaining - score(a);
    if (left < 2) continue;
    if (score(a) > score(pick) || (score(a) == score(pick) && setup_cost(a) < setup_cost(pick))) {
      pick = a;
    }
  }
  std::vector<TargetArea> out{pick};
  if (darts > 1) {
    const std::vector<TargetArea> rest = plan_turn(remaining - score(pick), darts - 1);
    out.insert(out.end(), rest.begin(), rest.end());
  }
  return out;
}

Turn::Turn(int remaining) : start_(remaining), remaining_(remaining) {
  check_range(remaining, kDartsPerTurn);
}

Turn::State Turn::add(const TargetArea& hit) {
  if (state_ != State::kInProgress) throw std::logic_error("turn: the turn is over");
  hits_.push_back(hit);
  const int left = remaining_ - score(hit);
  if (left < 0 || left == 1 || (left == 0 && !is_double_out(hit))) {
    remaining_ = start_;
    state_ = State::kBust;
  } else if (left == 0) {
    remaining_ = 0;
    state_ = State::kCheckedOut;
  } else {
    remaining_ = left;
    if (darts_left() == 0) state_ = State::kOver;
  }
  return state_;
}

std::vector<TargetArea> Turn::plan() const {
  if (state_ != State::kInProgress) return {};
  return plan_turn(remaining_, darts_left());
}

const char* to_string(Turn::State s) {
  switch (s) {
    case Turn::State::kInProgress:
      return "in progress";
    case Turn::State::kCheckedOut:
      return "checked out";
    case Turn::State::kBust:
      return "bust";
    case Turn::State::kOver:
      return "over";
  }
  return "?";
}

}  // namespace dartcatch::model
