#include "runtime/board_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dartcatch::runtime {

BoardOuterLoop::BoardOuterLoop(const OuterLoopParams& params) : params_(params) {}

void BoardOuterLoop::reset() {
  target_ = applied_ = standstill_ = standstill_sign_ = Pose::Zero();
  have_t_ = resting_ = false;
  updates_ = clamps_ = 0;
  head_ = count_ = 0;
}

Pose BoardOuterLoop::measured_at(double t) const {
  // Newest first: the first entry not after t (the oldest kept if t is older still).
  for (int k = 0; k < count_; ++k) {
    const Measured& m = history_[static_cast<std::size_t>((head_ - 1 - k + kHistory) % kHistory)];
    if (m.t <= t || k == count_ - 1) return m.pose;
  }
  return Pose::Constant(std::numeric_limits<double>::quiet_NaN());
}

const Pose& BoardOuterLoop::step(double t, const Pose& x_d, const Pose& target,
                                 const Pose& measured, const BoardSighting* seen, bool following) {
  history_[static_cast<std::size_t>(head_)] = {t, measured};
  head_ = (head_ + 1) % kHistory;
  count_ = std::min(count_ + 1, kHistory);
  const bool at_rest = (target - x_d).head<2>().norm() <= params_.rest_distance &&
                       std::abs(target[2] - x_d[2]) <= params_.rest_angle;
  const double dt = have_t_ ? std::max(0.0, t - last_t_) : 0.0;
  last_t_ = t;
  have_t_ = true;
  if (!params_.enabled || !following) {
    resting_ = false;  // a stop or a disabled robot: Δ holds, nothing is learnt
    return applied_;
  }
  if (!at_rest) {
    resting_ = false;
    standstill_.setZero();  // the friction of the next rest is its own
    standstill_sign_.setZero();
  } else if (!resting_) {
    resting_ = true;
    rest_since_ = t;
  }
  // A fit counts once x_d has rested for still_time before the fit's exposure (no stretch of
  // the cables under acceleration in it).
  if (seen != nullptr && resting_ && seen->capture_time >= rest_since_ + params_.still_time) {
    Pose estimate = measured_at(seen->capture_time) - seen->pose;
    estimate[2] = std::remainder(estimate[2], 2.0 * std::numbers::pi);
    if (estimate.allFinite()) target_ += params_.gain * (estimate - target_);
    const double r = target_.head<2>().norm();
    bool clamped = false;
    if (r > params_.max_offset) {
      target_.head<2>() *= params_.max_offset / r;
      clamped = true;
    }
    if (std::abs(target_[2]) > params_.max_angle) {
      target_[2] = std::clamp(target_[2], -params_.max_angle, params_.max_angle);
      clamped = true;
    }
    clamps_ += clamped ? 1 : 0;
    ++updates_;
  }
  // The standstill integrator on the encoders, once x_d has rested for still_time.
  if (resting_ && t >= rest_since_ + params_.still_time && params_.standstill_time_constant > 0.0) {
    // What the encoders still lack of x_d + Δ, with the set-point the controller has (the rate
    // limit may not have passed all of Δ + I on yet): (x_d + applied − I) − x̂.
    Pose e = x_d + applied_ - standstill_ - measured;
    e[2] = std::remainder(e[2], 2.0 * std::numbers::pi);
    // Per axis, until the encoder reaches its set-point once (the error changes sign): then I
    // holds until the next move. Integrating on would make the axis stick, slip past and stick
    // again around its set-point (stick-slip hunting).
    for (int i = 0; i < 3 && e.allFinite(); ++i) {
      const double sign = e[i] > 0.0 ? 1.0 : (e[i] < 0.0 ? -1.0 : 0.0);
      if (standstill_sign_[i] == 0.0) standstill_sign_[i] = sign;
      if (standstill_sign_[i] == 2.0 || sign != standstill_sign_[i]) {
        standstill_sign_[i] = 2.0;  // reached: hold
        continue;
      }
      standstill_[i] += (dt / params_.standstill_time_constant) * e[i];
    }
    const double r = standstill_.head<2>().norm();
    if (r > params_.standstill_max) standstill_.head<2>() *= params_.standstill_max / r;
    standstill_[2] =
        std::clamp(standstill_[2], -params_.standstill_max_angle, params_.standstill_max_angle);
  }
  // The controller's set-point changes by at most max_rate · dt per cycle.
  const Pose goal = target_ + standstill_;
  const Pose step(params_.max_rate * dt, params_.max_rate * dt, params_.max_angular_rate * dt);
  for (int i = 0; i < 3; ++i) {
    applied_[i] += std::clamp(goal[i] - applied_[i], -step[i], step[i]);
  }
  return applied_;
}

}  // namespace dartcatch::runtime
