#include "runtime/throw_score.hpp"

#include <cmath>
#include <limits>

namespace dartcatch::runtime {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void ThrowScore::score_truth(const BackendOutcome& o, const ThrowTiming& timing, double settled) {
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
  if (o.impacted && o.area == o.target) ++hits_;
}

void ThrowScore::score_estimate(const model::TargetArea& target, const Vec2& impact_board) {
  ThrowResult& r = last_;
  r = ThrowResult{};
  r.valid = true;
  r.truth = false;
  r.index = ++throws_;
  r.target = target;
  r.impact_board = impact_board;
  r.area = board_.area_at(impact_board);
  r.miss_distance = (impact_board - board_.target_position(target)).norm();
  // The release time is unknown on a robot.
  r.release_to_detection = r.release_to_first_prediction = r.release_to_impact = kNaN;
  r.release_to_settled = kNaN;
  if (r.area == r.target) ++hits_;
}

}  // namespace dartcatch::runtime
