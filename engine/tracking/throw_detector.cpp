#include "tracking/throw_detector.hpp"

namespace dartcatch::tracking {

ThrowEvent ThrowDetector::step(const Vec3& position, const Vec3& velocity, double tip_height) {
  if (!position.allFinite() || !velocity.allFinite()) return ThrowEvent::kNone;
  const double z = position.z();
  switch (state_) {
    case ThrowState::kHandHeld:
      if (z > params_.arm_z) {
        state_ = ThrowState::kArmed;
        return ThrowEvent::kArmed;
      }
      return ThrowEvent::kNone;
    case ThrowState::kArmed:
      // Sect. 7.4: airborne when ẑ_D < 1.8 m, moving towards the board.
      if (z < params_.airborne_z && -velocity.z() > params_.min_speed) {
        state_ = ThrowState::kAirborne;
        switch_position_ = position;
        return ThrowEvent::kThrowDetected;
      }
      return ThrowEvent::kNone;
    case ThrowState::kAirborne:
      if (tip_height <= params_.impact_margin) {  // hit before the prediction became valid
        state_ = ThrowState::kImpacted;
        return ThrowEvent::kImpact;
      }
      // Sect. 7.4: the prediction is used once the dart travelled 0.1 m and ẑ_D < 1.7 m.
      if ((position - switch_position_).norm() >= params_.valid_travel && z < params_.valid_z) {
        state_ = ThrowState::kPredicting;
        return ThrowEvent::kPredictionValid;
      }
      return ThrowEvent::kNone;
    case ThrowState::kPredicting:
      if (tip_height <= params_.impact_margin) {
        state_ = ThrowState::kImpacted;
        return ThrowEvent::kImpact;
      }
      return ThrowEvent::kNone;
    case ThrowState::kImpacted:
      return ThrowEvent::kNone;
  }
  return ThrowEvent::kNone;
}

}  // namespace dartcatch::tracking
