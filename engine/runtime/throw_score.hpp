#pragma once
// The session's score as the front end shows it (Snapshot::last_throw, throws, hits): each
// throw's result from the simulator's ground truth, or, on a robot, estimated from the last
// prediction of the impact point and the board pose (episode_recorder.hpp).

#include "model/dartboard.hpp"
#include "runtime/catch_supervisor.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/hardware.hpp"

namespace dartcatch::runtime {

class ThrowScore {
 public:
  explicit ThrowScore(const model::BoardParams& board) : board_(board) {}

  /// The simulated player's throw `o` is over. `timing`: the state machine's times of the
  /// episode; `settled`: the board at rest [s, engine time] (NaN if it never was).
  void score_truth(const BackendOutcome& o, const ThrowTiming& timing, double settled);
  /// A robot's throw at `target`: the impact point estimated in board coordinates [m].
  void score_estimate(const model::TargetArea& target, const Vec2& impact_board);

  [[nodiscard]] const ThrowResult& last() const { return last_; }
  [[nodiscard]] int throws() const { return throws_; }
  [[nodiscard]] int hits() const { return hits_; }

 private:
  model::Dartboard board_;
  ThrowResult last_;
  int throws_ = 0, hits_ = 0;
};

}  // namespace dartcatch::runtime
