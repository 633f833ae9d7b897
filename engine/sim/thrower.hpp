#pragma once
// The simulator's stochastic thrower and the "true" dart (issue 5 "Thrower"; thesis Sect. 6.2;
// shared/spec/PARAMETERS.md "Throws"; equations in docs/simulator.md "The thrower").
//
// A throw: a hand-held aiming phase (slow sway), a launch along a cubic Hermite curve into the
// release state, then the free flight of the TRUE dart until its tip meets the board surface
// z = board.surface_z. The release is aimed (chord-Newton on elevation and azimuth) so that the
// ESTIMATOR's nominal model (Eq. 6.21 with dart.yaml's constants) would hit the sampled aim
// point; the true dart then deviates: per-throw perturbed C_f, C_d, C_l, quadratic drag along
// the dart axis and the gyroscopic pitch–yaw coupling of a spinning dart, which the thesis
// neglects. Sampling, aiming and the hand motion are shared with sim::ThrowGenerator
// (tracking/throw_sampling.hpp), so a profile means the same in both.
//
// Frames: positions in the camera (= robot at rest, inertial) frame; the board pose [x, y, φ]
// places a board point b at r + R(φ) b (tracking/rotation_planner.hpp).
//
// Real-time: start() and advance() do not allocate, throw or lock (start runs the aiming
// iteration, a bounded few hundred RK4 steps); the constructor and profile_names() allocate.

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "common/types.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"
#include "sim/throw_sampling.hpp"
#include "sim/thrower_params.hpp"

namespace dartcatch::sim {

enum class ThrowPhase : std::uint8_t { kIdle, kHandHeld, kAirborne, kStuck, kMissedBoard };

[[nodiscard]] const char* to_string(ThrowPhase p);

struct ThrowOutcome {
  bool impacted = false;             ///< the tip met the board surface (kStuck)
  double impact_time = 0.0;          ///< [s] (simulation time)
  Vec3 tip_world = Vec3::Zero();     ///< tip at impact, camera (inertial) frame [m]
  Vec2 impact_board = Vec2::Zero();  ///< tip at impact in BOARD coordinates (board's pose then)
  model::TargetArea area;            ///< area hit (Ring::kMiss / kOffBoard possible)
  double miss_distance = 0.0;        ///< |impact_board − target point of the chosen target| [m]
  double release_time = 0.0;         ///< [s]
};

/// What the thrower drew for the current throw (ground truth for logs and tests).
struct ThrowDraw {
  sim::ThrowSample sample;  ///< release sample (right-handed, before mirroring)
  model::DartState release_state = model::DartState::Zero();  ///< as released (mirrored)
  double elevation = 0.0;                  ///< release velocity above horizontal [rad]
  double speed = 0.0;                      ///< release speed [m/s]
  Vec2 aim_point = Vec2::Zero();           ///< aimed point, robot frame at the board plane [m]
  double C_f = 0.0, C_d = 0.0, C_l = 0.0;  ///< the true dart's constants of this throw
  double roll_rate = 0.0;                  ///< p [rad/s]
  /// |tip − aim point| of the ESTIMATOR's model from this release [m] (how well the aiming
  /// converged; the true dart's deviation comes on top); +inf if it never reaches the board.
  double aim_error = 0.0;
  int redraws = 0;  ///< draws discarded because the aiming could not solve them (≤ 7)
};

class SimulatedThrower {
 public:
  /// Throws std::invalid_argument naming the profile if unknown (lists the known names).
  SimulatedThrower(const ThrowerSimParams& params, const model::DartParams& dart,
                   const model::BoardParams& board, std::string_view profile);
  /// The profiles by name ("amateur" default, "fast", "slow", "left_handed", "wild", …).
  static std::vector<std::string> profile_names(const ThrowerSimParams&);

  /// Starts a throw at time t0 [s]: hand-held phase, launch, release (per-throw perturbed true
  /// dart). `target` is the area the operator chose (only used for miss_distance).
  void start(std::uint64_t seed, double t0, const model::TargetArea& target);
  /// Advances the true dart to time t [s] (internal fixed RK4 grid of 1/integration_rate from
  /// the release, so results do not depend on how often advance() is called). `board_pose` is
  /// the EE/board pose [x [m], y [m], φ [rad]] in the camera frame at time t. Detects the tip
  /// crossing z = surface_z within a step (regula falsi on the step length), then sticks
  /// (kStuck, moving with the board) and fills outcome(). Beyond face_radius → kMissedBoard
  /// (flies on to the wall, surface_z − wall_depth, and stays there). No allocation.
  void advance(double t, const Pose& board_pose);

  /// The flying dart met a stuck dart (sim_world.hpp): its velocity's component against the unit
  /// `normal` (from the stuck dart towards it) is reversed and scaled by true_dart
  /// collision_restitution; nothing happens unless it is airborne and approaching. The flight
  /// then goes on from the state at the last advance(). No allocation.
  void deflect(const Vec3& normal);

  [[nodiscard]] ThrowPhase phase() const { return phase_; }
  /// True marker positions F, M, B in the camera frame [m] (valid unless kIdle).
  [[nodiscard]] std::array<Vec3, 3> markers() const;
  /// The true state at the last advance() time, in the estimator's layout (Eq. 6.8).
  [[nodiscard]] model::DartState true_state() const;
  [[nodiscard]] const ThrowOutcome& outcome() const { return outcome_; }
  /// Where the player's hand is [m]: at the dart's centre of mass while it is held, at the
  /// release point afterwards (the hand stays in view; a world's reflections and occlusion near
  /// the hand, sim::World). Meaningless while kIdle.
  [[nodiscard]] Vec3 hand_position() const {
    return phase_ == ThrowPhase::kHandHeld ? Vec3(z_now_.head<3>())
                                           : Vec3(draw_.release_state.head<3>());
  }
  [[nodiscard]] double release_time() const { return release_time_; }

  [[nodiscard]] const ThrowerProfile& profile() const { return profile_; }
  [[nodiscard]] const ThrowDraw& draw() const { return draw_; }
  /// The true dart's derivative (Eq. 6.21 + drag + coupling, docs/simulator.md); state
  /// [z (10), p]. Exposed for tests.
  using TrueState = Eigen::Matrix<double, model::kDartStateDim + 1, 1>;
  [[nodiscard]] TrueState true_derivative(const TrueState& s) const;

 private:
  /// Integrates the flight on the grid towards t until the tip falls below z_p − level; returns
  /// true with *t_cross and *s_cross set when it crossed at or before t.
  bool fly(double t, double level, double* t_cross, TrueState* s_cross);
  void hit_board(const TrueState& s, double t_cross, double t, const Pose& board_pose);
  [[nodiscard]] TrueState rk4(const TrueState& s, double h) const;
  [[nodiscard]] double tip_height(const TrueState& s) const;
  [[nodiscard]] model::DartState stuck_state(const Pose& board_pose) const;

  ThrowerProfile profile_;
  TrueDartParams true_;
  model::DartModel nominal_;     ///< the estimator's model (aiming)
  model::DartModel true_model_;  ///< this throw's perturbed constants
  model::Dartboard board_;
  sim::ThrowRng rng_;
  sim::HandMotion hand_;

  ThrowPhase phase_ = ThrowPhase::kIdle;
  model::TargetArea target_{};
  ThrowDraw draw_{};
  ThrowOutcome outcome_{};
  double t0_ = 0.0, release_time_ = 0.0, t_now_ = 0.0;
  double step_ = 0.0;     ///< RK4 step [s]
  double grid_t0_ = 0.0;  ///< origin of the RK4 grid: the release (then the face crossing) [s]
  std::int64_t k_ = 0;    ///< grid index: s_ is the state at grid_t0_ + k_·step_
  TrueState s_ = TrueState::Zero();
  TrueState next_ = TrueState::Zero();  ///< rk4(s_, step_), kept between calls
  bool next_valid_ = false;
  bool at_wall_ = false;  ///< kMissedBoard: the dart has reached the wall and stays there
  model::DartState z_now_ = model::DartState::Zero();
  Pose last_pose_ = Pose::Zero();
  double last_pose_t_ = 0.0;
  model::DartState z_impact_ = model::DartState::Zero();  ///< kStuck: state at impact, at rest
  Pose impact_pose_ = Pose::Zero();                       ///< board pose at impact
  Pose pose_now_ = Pose::Zero();                          ///< board pose of the last advance()
};

}  // namespace dartcatch::sim
