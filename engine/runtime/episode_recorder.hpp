#pragma once
// One armed episode — one throw file — the same for the lockstep loop (CatchLoop) and the
// real-time engine (PacedEngine): issue 15, item 1 ("logs of lockstep and live runs have the
// same events with the same meaning").
//
// An episode opens in the first control cycle whose state is armed (the supervisor reset the
// tracker at the arm, in that cycle's command handling) and closes in the first cycle whose
// state is none of armed, tracking, catching, hold — or when its owner closes it (a throw that
// missed the board while the board still waits). Per control cycle, after the control step:
//
//   on_cycle(rec, …)    opens the episode, writes the cycle row and the events of a state
//                       change (state change, throw detected, fault), keeps the shaped set-point
//                       for "board at rest" and the board pose at the impact; returns true when
//                       the state left the episode;
//   on_frame(row, …)    each frame the tracking stage processed, drained after on_cycle: written
//                       only if it was processed under the episode's tracker reset or a later one
//                       (the armed engine lost the dart and reset the tracker again: the frame's
//                       kEventTrackerReset shows it, and a replay resets there, so it reproduces
//                       the file bit for bit); its "first valid prediction" flag becomes an event
//                       at the time of the cycle that drained it;
//   close(rec, …)       when on_cycle returned true (or its owner ends the episode early).
//
// At the close: the "board at rest" event, the impact event and the outcome (the simulator's
// truth if known, else the estimate from the last valid prediction and the board pose x̂ at the
// impact). Real-time safe after construction: no allocation, no locks (the flight recorder's
// rings take the rows; its logger thread writes the files).

#include <cstdint>

#include "io/log/throw_log.hpp"
#include "model/dartboard.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/truth_source.hpp"

namespace dartcatch::runtime {

/// How a throw ended, as the simulation knows it (ground truth); `known` false on a robot.
struct EpisodeOutcome {
  bool known = false;
  bool impacted = false;  ///< the dart reached the board face
  model::TargetArea area{model::Ring::kMiss, 0};
  Vec2 impact_board = Vec2::Zero();  ///< [m]
  double impact_time = 0.0;          ///< engine time [s]
  double release_time = 0.0;         ///< engine time [s] (0: unknown)
};

/// What the header of a throw file says about its source.
struct EpisodeSource {
  int index = -1;            ///< the file's throw index (-1: the recorder's episode count)
  const char* profile = "";  ///< thrower profile ("" on a robot)
  std::uint64_t seed = 0;
  bool simulated = false;
};

class EpisodeRecorder {
 public:
  /// `recorder` may be null (no logs): the episode's bookkeeping runs all the same.
  EpisodeRecorder(const model::BoardParams& board, const CatchParams& params,
                  io::FlightRecorder* recorder);

  /// After each control step (see the file comment). `latest`: the tracking message the step
  /// used. True: the state left the episode — drain the cycle's frames, then close(). Real-time
  /// safe.
  [[nodiscard]] bool on_cycle(const ControlRecord& rec, const ControlStage& control,
                              const TrackingMessage& latest, const TruthSource* truth,
                              const EpisodeSource& source);
  /// A processed frame's row, processed under tracker reset `reset_count`, drained in the cycle
  /// at `cycle_time`; `start`: the tracker's start, given with the frame that applied the reset
  /// (TrackingStage::reset_applied), else null — the file keeps the start of the episode's first
  /// reset. Real-time safe.
  void on_frame(io::FrameSample& row, std::uint32_t reset_count, double cycle_time,
                const TruthSource* truth, const io::ThrowStart* start = nullptr);
  /// Closes the open episode at `rec` (nothing if none is open). `outcome` null or not known:
  /// the estimate from the last prediction if an impact was seen. Real-time safe.
  void close(const ControlRecord& rec, const ControlStage& control, const EpisodeOutcome* outcome,
             const TruthSource* truth);
  /// Closes an open episode as it stands (no outcome: the engine stops). Real-time safe.
  void abandon(double time);

  [[nodiscard]] bool open() const { return open_; }
  [[nodiscard]] int episodes() const { return episodes_; }
  [[nodiscard]] const model::TargetArea& target() const { return target_; }
  /// "Board at rest" of the episode: SettleDetector on x_d while catching, up to the impact at
  /// `impact_time` (the simulation's truth, else the engine's detected impact) [s]; NaN if none.
  [[nodiscard]] double settled_time(double impact_time) const {
    return settle_.settled_time(impact_time);
  }
  /// A robot's result: the last valid prediction at the board pose x̂ at the impact.
  [[nodiscard]] bool impact_seen() const { return impact_seen_; }
  [[nodiscard]] Vec2 estimated_impact_board() const;

  /// States of an armed episode.
  [[nodiscard]] static bool in_episode(CatchState s);

 private:
  void begin(const ControlRecord& rec, const ControlStage& control, const EpisodeSource& source);
  void record_cycle(const ControlRecord& rec, const ControlStage& control,
                    const TruthSource* truth);

  model::Dartboard board_;
  io::FlightRecorder* recorder_;
  SettleDetector settle_;
  bool open_ = false;
  bool impact_seen_ = false;
  int episodes_ = 0;
  std::uint32_t reset_count_ = 0;  ///< tracker reset of the open episode
  model::TargetArea target_;
  CatchState last_state_ = CatchState::kDisabled;
  CatchState recorded_state_ = CatchState::kDisabled;
  double start_time_ = 0.0;  ///< engine time the open episode began [s]
  Pose board_at_impact_ = Pose::Zero();
  Vec2 last_prediction_ = Vec2::Zero();
  io::CycleSample cycle_row_;
};

}  // namespace dartcatch::runtime
