#pragma once
// The outer loop of the board seen by the cameras (issue 17 item 2; thesis Ch. 8 outlook):
//
//   x_set ─► OTG ─► shaper ─► x_d ──(+ Δ + I)──► PD+ ─► robot ─► board ─► cameras ─► fit x_b
//                                   ▲                   │ x̂ (encoders)                │
//                                   └── Δ ← Δ + k (x̂ − x_b − Δ), I ← I + (x_d + Δ − x̂) dt/τ
//                                       while x_d rests (within rest_distance of x_set)
//
// The planner works in the cameras' frame: x_set is where the board must be *as the cameras see
// it* for the target point to meet the impact the cameras predict. Δ is what the robot must be
// told beyond x_d for the board to be seen at x_d: the camera↔robot registration, the board's
// mounting and the static deflection of cables and frame, in one offset between the pose the
// engine measures (the forward kinematics x̂ of the encoders) and the board the cameras see.
// Each board fit seen while the shaped set-point x_d rests — within rest_distance, rest_angle of
// the generator's target: at home before the throw, and after the catch's move until the impact,
// while the target still creeps with each new prediction — estimates it,
//
//   d̂ = x̂(t_capture) − x_b        (x_b: the fit, exposed at t_capture; x̂ kept for 32 ms)
//
// and Δ follows the estimates by a first-order filter, Δ ← Δ + gain (d̂ − Δ). The controller's
// own following error does not enter (x̂ and x_b are the same instant), so an update never
// feeds back on itself; while x_d moves, the cables' elastic stretch under acceleration would,
// so nothing is learnt then. The controller sees Δ through a rate limit (max_rate,
// max_angular_rate), so that an update never steps the set-point; |Δ| is clamped (max_offset,
// max_angle) and each clamp counted.
//
// The controller's standstill error under stiction (the motors stop short of x_d + Δ: ≈ 0.3 mm
// and 7.5 mrad after a catch's move) is the second part: while x_d rests, an integrator on the
// encoders, I ← I + (dt / τ) (x_d + Δ − x̂) (τ = standstill_time_constant; 8 kHz, no camera
// latency), adds to the offset until x̂ reads x_d + Δ — per axis until its error first changes
// sign, then it holds (integrating on would make the axis stick, slip past and stick again:
// stick-slip hunting); it restarts from zero with each move (the friction of the next rest is
// its own) and is clamped (standstill_max, standstill_max_angle).
// The controller's set-point is x_d + Δ + I through the rate limit. What is left: the board's
// vibration and lag at the impact.
//
// A stop never moves Δ: while the controller is not following set-points (stop ramp, disabled,
// fault) the integrator and the rate limit hold, and the stop ramp starts from the set-point
// the controller had, Δ included.
//
// step() is real-time safe (no allocation, no exceptions).

#include <array>
#include <cstdint>

#include "common/types.hpp"
#include "runtime/runtime_params.hpp"

namespace dartcatch::runtime {

/// One board fit (tracking::BoardPose) as the control stage receives it.
struct BoardSighting {
  Pose pose = Pose::Zero();   ///< seen planar board pose [x, y, φ] (cameras' frame)
  double capture_time = 0.0;  ///< its mid-exposure [s]
};

class BoardOuterLoop {
 public:
  explicit BoardOuterLoop(const OuterLoopParams& params);

  /// One control cycle at time t [s]: the shaped set-point x_d and the generator's target (x_d
  /// rests while within rest_distance, rest_angle of it), the measured pose x̂ (forward
  /// kinematics), a new fit or nullptr, and whether the controller follows set-points now.
  /// Returns the offset the controller's set-point gets this cycle (Δ + I, rate-limited).
  /// Real-time safe.
  const Pose& step(double t, const Pose& x_d, const Pose& target, const Pose& measured,
                   const BoardSighting* seen, bool following);

  /// Δ = 0, nothing learnt (a new session, or the loop switched off).
  void reset();

  [[nodiscard]] const Pose& offset() const { return applied_; }
  [[nodiscard]] const Pose& learnt() const { return target_; }
  [[nodiscard]] const Pose& standstill() const { return standstill_; }
  [[nodiscard]] std::uint64_t updates() const { return updates_; }
  [[nodiscard]] std::uint64_t clamps() const { return clamps_; }
  [[nodiscard]] const OuterLoopParams& params() const { return params_; }

 private:
  OuterLoopParams params_;
  double last_t_ = 0.0;
  bool have_t_ = false;
  double rest_since_ = 0.0;  ///< x_d at rest since [s]
  bool resting_ = false;
  Pose target_ = Pose::Zero();      ///< learnt Δ (registration)
  Pose standstill_ = Pose::Zero();  ///< I (the controller's standstill error)
  /// Per axis: the sign of the first standstill error of this rest (±1), 0 before it, 2 once
  /// the error changed sign (the axis reached its set-point: I holds).
  Pose standstill_sign_ = Pose::Zero();
  Pose applied_ = Pose::Zero();  ///< Δ after the rate limit
  /// x̂ of the last kHistory cycles (32 ms at 8 kHz: the cameras' latency is 3–5 ms), for the
  /// pose measured when a frame was exposed.
  static constexpr int kHistory = 256;
  struct Measured {
    double t;
    Pose pose;
  };
  std::array<Measured, kHistory> history_{};
  int head_ = 0, count_ = 0;
  [[nodiscard]] Pose measured_at(double t) const;
  std::uint64_t updates_ = 0, clamps_ = 0;
};

}  // namespace dartcatch::runtime
