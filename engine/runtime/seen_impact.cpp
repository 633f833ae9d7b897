#include "runtime/seen_impact.hpp"

#include "runtime/catch_stages.hpp"

namespace dartcatch::runtime {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void OffsetEstimate::add(const Vec2& v) {
  if (!v.allFinite()) return;
  ++n_;
  sum_ += v;
  sum_sq_ += v.cwiseProduct(v);
}

Vec2 OffsetEstimate::mean() const { return n_ > 0 ? Vec2(sum_ / n_) : Vec2::Constant(kNaN); }

Vec2 OffsetEstimate::standard_error() const {
  if (n_ < 2) return Vec2::Constant(kNaN);
  const Vec2 m = mean();
  const Vec2 var = (sum_sq_ - n_ * m.cwiseProduct(m)) / (n_ - 1);
  return (var.cwiseMax(0.0) / n_).cwiseSqrt();
}

void SeenImpact::on_cycle(CatchState s, const TrackingMessage& m, bool new_frame) {
  if (s == CatchState::kArmed && last_ != CatchState::kArmed) *this = SeenImpact{};
  last_ = s;
  if (!new_frame) return;
  if (s == CatchState::kCatching && m.impact_on_board_valid) predicted_ = m.impact_on_board;
  if (s == CatchState::kHold && m.tip_on_board_valid) {
    sum_ += m.tip_on_board;
    ++frames_;
  }
}

Vec2 SeenImpact::seen() const { return frames_ > 0 ? Vec2(sum_ / frames_) : Vec2::Constant(kNaN); }

}  // namespace dartcatch::runtime
