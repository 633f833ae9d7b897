#pragma once
// Throw detection state machine (thesis Sect. 6.4 "a state-machine detects a valid throw based
// on the history of the distance to the dartboard and the velocity towards the dartboard",
// thresholds of Sect. 7.4 read in ERRATA.md).
//
//   kHandHeld ──(seen with ẑ_D > arm_z)──► kArmed ──(ẑ_D < airborne_z and −ż_D > min_speed)──►
//   kAirborne ──(travelled valid_travel since the switch and ẑ_D < valid_z)──► kPredicting
//   ──(tip within impact_margin of the board plane z_p)──► kImpacted   (also from kAirborne)
//
// Arming keeps a dart that is already in the board (ẑ_D ≈ z_p < airborne_z) or one that never
// came from the thrower's side from being taken for a throw. Real-time safe.

#include <cstdint>

#include "common/types.hpp"
#include "tracking/observer_params.hpp"

namespace dartcatch::tracking {

enum class ThrowState : std::uint8_t { kHandHeld, kArmed, kAirborne, kPredicting, kImpacted };

/// What happened in one step (a step reports at most one transition).
enum class ThrowEvent : std::uint8_t { kNone, kArmed, kThrowDetected, kPredictionValid, kImpact };

class ThrowDetector {
 public:
  explicit ThrowDetector(const ThrowDetectorParams& params) : params_(params) {}

  void reset() {
    state_ = ThrowState::kHandHeld;
    switch_position_ = Vec3::Zero();
  }

  /// One step with the posterior estimate: position r̂_D [m], velocity [m/s] and the tip's
  /// distance to the board plane h_p (Eq. 6.41) [m]. Real-time safe.
  [[nodiscard]] ThrowEvent step(const Vec3& position, const Vec3& velocity, double tip_height);

  [[nodiscard]] ThrowState state() const { return state_; }
  [[nodiscard]] bool airborne() const { return state_ >= ThrowState::kAirborne; }
  [[nodiscard]] bool prediction_valid() const { return state_ == ThrowState::kPredicting; }
  /// r̂_D when the throw was detected [m].
  [[nodiscard]] const Vec3& switch_position() const { return switch_position_; }
  [[nodiscard]] const ThrowDetectorParams& params() const { return params_; }

 private:
  ThrowDetectorParams params_;
  ThrowState state_ = ThrowState::kHandHeld;
  Vec3 switch_position_ = Vec3::Zero();
};

}  // namespace dartcatch::tracking
