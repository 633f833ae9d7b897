#pragma once
// The session's score as the front end shows it (Snapshot::last_throw, throws, hits): each
// throw's result from the simulator's ground truth, or, on a robot, estimated from the last
// prediction of the impact point and the board pose (episode_recorder.hpp).

#include "model/dartboard.hpp"
#include "runtime/catch_supervisor.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/hardware.hpp"
#include "runtime/seen_impact.hpp"

namespace dartcatch::runtime {

class ThrowScore {
 public:
  explicit ThrowScore(const model::BoardParams& board) : board_(board) {}

  /// The simulated player's throw `o` is over. `timing`: the state machine's times of the
  /// episode; `settled`: the board at rest [s, engine time] (NaN if it never was).
  /// `seen`: what the cameras saw of it (seen_impact.hpp).
  void score_truth(const BackendOutcome& o, const ThrowTiming& timing, double settled,
                   const SeenImpact& seen);
  /// A robot's throw at `target`: the impact point in board coordinates [m] — where the cameras
  /// saw the stuck dart if they did, else `estimated` (from the last prediction and x̂).
  void score_estimate(const model::TargetArea& target, const Vec2& estimated,
                      const SeenImpact& seen);
  /// The aim offset now in force (prediction.yaml rotation.aim_offset) [m]: each later throw's
  /// landing is counted without it, so the throws before a change still count.
  void set_aim_offset(const Vec2& a) { aim_offset_ = a; }

  [[nodiscard]] const ThrowResult& last() const { return last_; }
  [[nodiscard]] int throws() const { return throws_; }
  [[nodiscard]] int hits() const { return hits_; }
  [[nodiscard]] SessionOffset session_offset() const;

 private:
  void take_seen(const SeenImpact* seen);  ///< nullptr: none (NaN)

  model::Dartboard board_;
  ThrowResult last_;
  int throws_ = 0, hits_ = 0;
  OffsetEstimate landing_, prediction_;
  Vec2 aim_offset_ = Vec2::Zero();
};

}  // namespace dartcatch::runtime
