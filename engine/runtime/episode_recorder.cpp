// One armed episode, one throw file (episode_recorder.hpp).

#include "runtime/episode_recorder.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace dartcatch::runtime {

namespace {

/// Shaped set-points kept for "board at rest" (2 s at 8 kHz; a flight lasts < 1 s).
constexpr std::size_t kSettleCapacity = 16384;

}  // namespace

bool EpisodeRecorder::in_episode(CatchState s) {
  return s == CatchState::kArmed || s == CatchState::kTracking || s == CatchState::kCatching ||
         s == CatchState::kHold;
}

EpisodeRecorder::EpisodeRecorder(const model::BoardParams& board, const CatchParams& params,
                                 io::FlightRecorder* recorder)
    : board_(board), recorder_(recorder), settle_(params, kSettleCapacity) {}

bool EpisodeRecorder::on_cycle(const ControlRecord& rec, const ControlStage& control,
                               const TrackingMessage& latest, const TruthSource* truth,
                               const EpisodeSource& source) {
  const CatchState s = rec.state;
  if (!open_ && s == CatchState::kArmed) begin(rec, control, source);
  if (!open_) {
    last_state_ = s;
    return false;
  }
  if (!in_episode(s)) return true;  // close() writes the row of the state change
  if (s == CatchState::kCatching) settle_.add(rec.time, rec.shaped.position);
  if (s == CatchState::kHold && last_state_ == CatchState::kCatching) {
    board_at_impact_ = rec.control.pose;
    impact_seen_ = true;
    if (latest.impact_valid) last_prediction_ = latest.predicted_impact;
  }
  if (s == CatchState::kCatching && latest.impact_valid) last_prediction_ = latest.predicted_impact;
  record_cycle(rec, control, truth);
  last_state_ = s;
  return false;
}

void EpisodeRecorder::on_frame(io::FrameSample& row, std::uint32_t reset_count, double cycle_time,
                               const TruthSource* truth, const io::ThrowStart* start) {
  // A frame processed before the episode's reset belongs to the state before the arm; one
  // processed under a later reset (the armed engine lost the dart: tracking → armed) is this
  // episode's — its tracker event kEventTrackerReset tells a replay where.
  const bool before_episode = static_cast<std::int32_t>(reset_count - reset_count_) < 0;
  if (!open_ || recorder_ == nullptr || !recorder_->recording() || before_episode) return;
  if (start != nullptr && reset_count == reset_count_) (void)recorder_->set_throw_start(*start);
  if (truth != nullptr) truth->fill_truth(row);
  (void)recorder_->push(row);
  if ((row.events & tracking::kEventFirstValidPrediction) != 0) {
    (void)recorder_->push_event(cycle_time, io::EventKind::kFirstValidPrediction,
                                "first valid prediction");
  }
}

void EpisodeRecorder::begin(const ControlRecord& rec, const ControlStage& control,
                            const EpisodeSource& source) {
  open_ = true;
  start_time_ = rec.time;
  impact_seen_ = false;
  settle_.clear();
  target_ = control.supervisor().target();
  // The supervisor reset the tracker at the arm (in this cycle's command handling): the file
  // holds only frames processed after that reset.
  reset_count_ = control.request().reset_count;
  recorded_state_ = last_state_;  // the state before the arm: the first event is "… -> armed"
  ++episodes_;
  if (recorder_ == nullptr) return;
  io::ThrowHeader h;
  h.index = static_cast<std::uint32_t>(source.index >= 0 ? source.index : episodes_);
  h.start_time = rec.time;
  h.wall_time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  h.target = target_;
  std::snprintf(h.thrower_profile.data(), h.thrower_profile.size(), "%s", source.profile);
  h.seed = source.seed;
  h.simulated = source.simulated ? 1 : 0;
  (void)recorder_->begin_throw(h);
}

void EpisodeRecorder::record_cycle(const ControlRecord& rec, const ControlStage& control,
                                   const TruthSource* truth) {
  if (recorder_ == nullptr || !recorder_->recording()) return;
  fill_cycle_sample(rec, control.drives(), cycle_row_);
  if (truth != nullptr) truth->fill_truth(cycle_row_);
  (void)recorder_->push(cycle_row_);
  record_state_events(*recorder_, rec, control.supervisor().reason(), recorded_state_);
}

Vec2 EpisodeRecorder::estimated_impact_board() const {
  return model::world_to_board(board_at_impact_, last_prediction_);
}

void EpisodeRecorder::close(const ControlRecord& rec, const ControlStage& control,
                            const EpisodeOutcome* outcome, const TruthSource* truth) {
  if (!open_) return;
  open_ = false;
  last_state_ = rec.state;
  if (recorder_ == nullptr || !recorder_->recording()) return;
  record_cycle(rec, control, truth);  // the state change that ended the episode
  // The simulated player's outcome is this episode's only if its dart was released or hit the
  // board during it: an episode that a stop ended before any throw must not carry the outcome
  // of the player's previous throw ("no throw" in the replay browser, not "OFF ✘ miss").
  const bool known = outcome != nullptr && outcome->known &&
                     (outcome->release_time >= start_time_ ||
                      (outcome->impacted && outcome->impact_time >= start_time_));
  if (outcome != nullptr && outcome->known && !known) outcome = nullptr;
  // Up to the impact: the simulation's truth, else the impact the engine detected.
  const bool true_impact = outcome != nullptr && outcome->known && outcome->impacted;
  const double impact = true_impact    ? outcome->impact_time
                        : impact_seen_ ? control.supervisor().timing().impact
                                       : std::numeric_limits<double>::infinity();
  const double settled = settle_.settled_time(impact);
  if (std::isfinite(settled)) {
    (void)recorder_->push_event(settled, io::EventKind::kBoardSettled, "board at rest");
  }
  io::ThrowOutcome o;
  o.end_time = rec.time;
  const Vec2 target_point = board_.target_position(target_);
  if (outcome != nullptr && outcome->known) {
    o.truth = 1;
    o.has_impact = outcome->impacted ? 1 : 0;
    o.area = outcome->impacted ? outcome->area : model::TargetArea{model::Ring::kOffBoard, 0};
    o.impact_board = {outcome->impact_board.x(), outcome->impact_board.y()};
    o.miss_distance = outcome->impacted ? (outcome->impact_board - target_point).norm() : 0.0;
    o.impact_time = outcome->impact_time;
    o.release_time = std::isfinite(outcome->release_time) ? outcome->release_time : 0.0;
  } else if (impact_seen_) {
    const Vec2 b = estimated_impact_board();
    o.truth = 0;
    o.has_impact = 1;
    o.area = board_.area_at(b);
    o.impact_board = {b.x(), b.y()};
    o.miss_distance = (b - target_point).norm();
    o.impact_time = control.supervisor().timing().impact;
  }
  if (o.has_impact) (void)recorder_->push_event(o.impact_time, io::EventKind::kImpact, "impact");
  (void)recorder_->end_throw(o);
}

void EpisodeRecorder::abandon(double time) {
  open_ = false;
  if (recorder_ == nullptr || !recorder_->recording()) return;
  io::ThrowOutcome o;  // closed as it stands: no outcome known
  o.end_time = time;
  (void)recorder_->end_throw(o);
}

}  // namespace dartcatch::runtime
