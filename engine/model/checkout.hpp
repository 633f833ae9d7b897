#pragma once
// A turn of 501 with double out (issue 19 item 4): the checkout planner and the turn's score.
//
// Rules: a turn is up to three darts; each dart subtracts its area's score (model::score) from
// the remaining score. The game is won when a dart brings it to exactly 0 with a double — the
// double ring or the bull (50), which counts as a double. A dart that leaves less than 0, exactly
// 1, or 0 with anything but a double is a bust: the turn ends and the remaining score goes back
// to what it was before the turn.
//
// The planner proposes the darts of the turn for a remaining score:
//   - a checkout if one exists with the darts left: the fewest darts; among those, set-up darts
//     on trebles before singles before bulls before doubles (a treble's neighbours and its own
//     single still leave a finish), the finishing double by the preference of kDoublePreference
//     (D20, D16, D8 … halve well after a miss into the single), then the highest first dart;
//   - else (more than 170, or one of the scores no three darts finish: 169, 168, 166, 165, 163,
//     162, 159) a scoring turn: each dart the highest scoring area that leaves at least 2, planned
//     again with the darts left once a checkout is possible — e.g. 501 → T20 T20 T20.
// 170 → T20 T20 BULL, 40 → D20, 3 → S1 D1. Not real-time safe (it allocates): for front ends.

#include <optional>
#include <vector>

#include "model/dartboard.hpp"

namespace dartcatch::model {

inline constexpr int kDartsPerTurn = 3;
inline constexpr int kGameStart = 501;

/// True for the double ring and the bull (50): the areas that finish a game.
[[nodiscard]] bool is_double_out(const TargetArea& a);

/// The darts the planner proposes for `remaining` (2…501) with `darts` (1…3) darts left in the
/// turn: a checkout, or a scoring turn (never empty). std::invalid_argument outside those ranges.
[[nodiscard]] std::vector<TargetArea> plan_turn(int remaining, int darts = kDartsPerTurn);
/// A checkout of `remaining` in at most `darts` darts (the planner's choice), if one exists.
[[nodiscard]] std::optional<std::vector<TargetArea>> checkout(int remaining,
                                                              int darts = kDartsPerTurn);

/// One turn's bookkeeping.
class Turn {
 public:
  enum class State : std::uint8_t {
    kInProgress,  ///< darts left, the game goes on
    kCheckedOut,  ///< the last dart finished the game on a double
    kBust,        ///< the last dart busted: remaining back to the turn's start
    kOver,        ///< three darts thrown without finishing
  };

  /// A turn starting at `remaining` (2…501, else std::invalid_argument).
  explicit Turn(int remaining);

  /// The area a dart hit. Only while in progress (else std::logic_error).
  State add(const TargetArea& hit);

  [[nodiscard]] State state() const { return state_; }
  [[nodiscard]] int start() const { return start_; }
  /// The remaining score now (after a bust: the turn's start).
  [[nodiscard]] int remaining() const { return remaining_; }
  [[nodiscard]] int darts_thrown() const { return static_cast<int>(hits_.size()); }
  [[nodiscard]] int darts_left() const { return kDartsPerTurn - darts_thrown(); }
  [[nodiscard]] const std::vector<TargetArea>& hits() const { return hits_; }
  /// Points the turn scored (0 after a bust).
  [[nodiscard]] int scored() const { return start_ - remaining_; }
  /// The planner's darts for what is left of the turn (empty once it is not in progress).
  [[nodiscard]] std::vector<TargetArea> plan() const;

 private:
  int start_;
  int remaining_;
  State state_ = State::kInProgress;
  std::vector<TargetArea> hits_;
};

[[nodiscard]] const char* to_string(Turn::State s);

}  // namespace dartcatch::model
