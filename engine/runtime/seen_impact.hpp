#pragma once
// What the cameras see after the impact (issue 17 item 3): the stuck dart's tip on the board as
// the cameras see the board, against the impact the engine predicted — per throw, and over a
// session the systematic offset between the two, which the operator may correct for with
// prediction.yaml rotation.aim_offset (docs/operator-app.md "Seen impact").
//
// Per frame the tracking stage puts two points into its message, both in the coordinates of the
// board fitted in that frame (tracking::BoardPose, board.yaml's: x right, y up from the bull):
//   - while a dart flies, the newest valid prediction of its impact on the face plane;
//   - while a dart rests (a static track: held, or stuck in the board), its tip (Eq. 6.10's
//     model of the dart, the estimate ẑ).
// SeenImpact keeps, per episode, the last prediction made while catching and the mean of the
// tips seen while the board holds after the impact. Both sides use the same board fit as their
// frame, so the camera↔robot registration and the board's mounting cancel.

#include <limits>

#include "common/types.hpp"
#include "runtime/engine_api.hpp"

namespace dartcatch::runtime {

struct TrackingMessage;

/// The mean and its standard error of 2-D samples (one per throw) [m].
class OffsetEstimate {
 public:
  void add(const Vec2& v);
  void clear() { *this = OffsetEstimate{}; }
  [[nodiscard]] int count() const { return n_; }
  /// NaN without samples.
  [[nodiscard]] Vec2 mean() const;
  /// Standard error of the mean per axis, s / √n (NaN below two samples).
  [[nodiscard]] Vec2 standard_error() const;

 private:
  int n_ = 0;
  Vec2 sum_ = Vec2::Zero(), sum_sq_ = Vec2::Zero();
};

/// One episode's predicted and seen impact, on the control thread. Real-time safe.
class SeenImpact {
 public:
  /// The control cycle's state `s` and the tracking message it used; `new_frame`: the message
  /// is newer than the last cycle's. Starts over when the state enters kArmed.
  void on_cycle(CatchState s, const TrackingMessage& m, bool new_frame);

  /// The last valid prediction while catching, on the seen board [m] (NaN if none).
  [[nodiscard]] const Vec2& predicted() const { return predicted_; }
  /// The stuck dart's tip averaged over the hold's frames, on the seen board [m] (NaN if none).
  [[nodiscard]] Vec2 seen() const;
  [[nodiscard]] int seen_frames() const { return frames_; }
  /// Both exist: seen − predicted is one sample of the session's offset.
  [[nodiscard]] bool valid() const { return frames_ > 0 && predicted_.allFinite(); }

 private:
  CatchState last_ = CatchState::kDisabled;
  Vec2 predicted_ = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec2 sum_ = Vec2::Zero();
  int frames_ = 0;
};

}  // namespace dartcatch::runtime
