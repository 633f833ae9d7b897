#include "runtime/throw_score.hpp"

#include <cmath>
#include <limits>

namespace dartcatch::runtime {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void ThrowScore::score_truth(const BackendOutcome& o, const ThrowTiming& timing, double settled,
                             const SeenImpact& seen) {
  ThrowResult& r = last_;
  r = ThrowResult{};
  r.valid = true;
  r.truth = true;
  r.index = ++throws_;
  r.armed = o.armed;
  r.target = o.target;
  r.area = o.impacted ? o.area : model::TargetArea{model::Ring::kOffBoard, 0};
  r.impact_board = o.impact_board;
  r.miss_distance = o.impacted ? (o.impact_board - board_.target_position(o.target)).norm() : kNaN;
  // The state machine's timings belong to this throw only if the board tried to catch it.
  const auto after_release = [&o](double t) {
    return !o.armed || !(t >= 0.0) ? kNaN : t - o.release_time;
  };
  r.release_to_detection = after_release(timing.detected);
  r.release_to_first_prediction = after_release(timing.first_prediction);
  r.release_to_settled = std::isfinite(settled) ? after_release(settled) : kNaN;
  r.release_to_impact = o.impacted ? o.impact_time - o.release_time : kNaN;
  take_seen(o.armed ? &seen : nullptr);  // an unarmed throw had no episode of its own
  if (o.impacted && o.area == o.target) ++hits_;
}

void ThrowScore::score_estimate(const model::TargetArea& target, const Vec2& estimated,
                                const SeenImpact& seen) {
  ThrowResult& r = last_;
  r = ThrowResult{};
  r.valid = true;
  r.truth = false;
  r.index = ++throws_;
  r.target = target;
  r.impact_board = seen.seen_frames() > 0 ? seen.seen() : estimated;
  r.area = board_.area_at(r.impact_board);
  r.miss_distance = (r.impact_board - board_.target_position(target)).norm();
  // The release time is unknown on a robot.
  r.release_to_detection = r.release_to_first_prediction = r.release_to_impact = kNaN;
  r.release_to_settled = kNaN;
  take_seen(&seen);
  if (r.area == r.target) ++hits_;
}

void ThrowScore::take_seen(const SeenImpact* seen) {
  ThrowResult& r = last_;
  const SeenImpact none;
  const SeenImpact& s = seen != nullptr ? *seen : none;
  r.predicted_impact_board = s.predicted();
  r.seen_impact_board = s.seen();
  r.seen_frames = s.seen_frames();
  r.seen_minus_predicted =
      s.valid() ? Vec2(r.seen_impact_board - r.predicted_impact_board) : Vec2::Constant(kNaN);
  r.aim_offset = aim_offset_;
  r.seen_minus_target = r.seen_impact_board - board_.target_position(r.target);
  landing_.add(r.seen_minus_target - aim_offset_);  // NaN (not counted) without a seen impact
  prediction_.add(r.seen_minus_predicted);
}

SessionOffset ThrowScore::session_offset() const {
  SessionOffset s;
  s.throws = landing_.count();
  s.landing = landing_.mean();
  s.landing_se = landing_.standard_error();
  s.prediction = prediction_.mean();
  s.prediction_se = prediction_.standard_error();
  s.aim_offset = aim_offset_;
  return s;
}

}  // namespace dartcatch::runtime
