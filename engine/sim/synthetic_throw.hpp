#pragma once
// Seeded synthetic throws generated from the dart model itself (no model mismatch: the
// simulator of a sibling issue adds that). Offline tool for tests, benchmarks and reports: it
// allocates and is NOT real-time safe.
//
// A throw: a hand-held aiming phase (slow sinusoidal sway of position and attitude), then a
// launch of launch_duration along a cubic Hermite curve that ends in the release state, then the
// airborne model of Eq. 6.21 integrated with RK4 until the tip reaches the board plane z_p
// (Eq. 6.41), then the dart sticks in the board. The release direction is solved (Newton on the
// elevation and azimuth) so that the dart hits the sampled aim point. Camera frames follow
// camera.yaml: per-axis Gaussian noise, missing markers as a two-state Markov chain (bursts),
// 0..n ghosts, latency with jitter, and shuffled marker order.

#include <cstdint>
#include <vector>

#include "common/camera_frame.hpp"
#include "model/dart_model.hpp"
#include "sim/camera_params.hpp"
#include "sim/synthetic_throw_params.hpp"

namespace dartcatch::sim {

struct TruthSample {
  double t;                  ///< capture time [s]
  model::DartState z;        ///< true state (velocities of the hand-held phase are filled too)
  model::FlightStage stage;  ///< hand-held until release
};

struct SyntheticThrow {
  std::vector<CameraFrame> frames;   ///< in arrival order
  std::vector<TruthSample> truth;    ///< one per frame, same order
  double release_time = 0.0;         ///< [s]
  double impact_time = 0.0;          ///< tip reaches z_p [s]
  Vec2 impact_point = Vec2::Zero();  ///< true (x, y) of the tip at impact [m]
  Vec2 aim_point = Vec2::Zero();     ///< the sampled aim point [m]
  model::DartState release_state = model::DartState::Zero();
  double elevation = 0.0;  ///< release velocity above horizontal [rad]
};

/// Integrates the airborne model with RK4 (step dt) from z until the tip reaches z_p; returns
/// the tip's impact point and time, or false if it does not arrive within t_max.
bool simulate_impact(const model::DartModel& model, const model::DartState& z0, double z_p,
                     double dt, double t_max, Vec2* impact, double* t_impact);

class ThrowGenerator {
 public:
  ThrowGenerator(const model::DartModel& model, const CameraParams& camera,
                 const ThrowerParams& thrower, double board_z);

  /// The throw of this seed (deterministic). `extra_dart`: also show a second, static dart with
  /// its centre of mass there [m], pointing at the board (ϑ = ψ = 0) — for the two-darts tests
  /// (e.g. one stuck in the board at z = z_p + l_T, or one held still in the other hand).
  [[nodiscard]] SyntheticThrow generate(std::uint64_t seed, const Vec3* extra_dart = nullptr) const;

  /// Camera frames of a given truth sequence (used by generate(); exposed for tests).
  [[nodiscard]] const CameraParams& camera() const { return camera_; }

 private:
  const model::DartModel& model_;
  CameraParams camera_;
  ThrowerParams thrower_;
  double board_z_;
};

}  // namespace dartcatch::sim
