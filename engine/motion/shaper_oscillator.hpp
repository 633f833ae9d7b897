#pragma once
// Analysis helpers for input shaping (not real-time code, used by tests and the robustness
// study `dartcatch-cli shaper-robustness`): the damped frame oscillator of Eq. 5.5 driven by the
// EE's reaction force, and a reference straight move from rest.

#include <vector>

#include "motion/trajectory.hpp"

namespace dartcatch::motion {

/// Frame x-mode of Eq. 5.5 (thesis Sect. 7.3) as a modal oscillator driven by the reaction
/// force of the EE, −m_EE a_x:   m_f (ẍ_f + 2ζω₀ẋ_f + ω₀² x_f) = −m_EE a_x.
struct FrameMode {
  double frequency = 6.0;     ///< f_0 = ω₀ / 2π [Hz] (Eq. 7.5: ω₀ = 36.9 s⁻¹)
  double damping = 0.037;     ///< ζ [1] (Eq. 7.5: 0.0373)
  double mass_ratio = 0.125;  ///< m_EE / m_f [1]
};

class FrameOscillator {
 public:
  explicit FrameOscillator(const FrameMode& mode) : mode_(mode) {}
  /// Advances by `dt` [s] with the EE acceleration `a_x` [m/s²] held constant (ZOH), RK4.
  void step(double a_x, double dt);
  [[nodiscard]] double position() const { return x_; }  ///< x_f [m]
  [[nodiscard]] double velocity() const { return v_; }  ///< ẋ_f [m/s]
  /// Envelope of the free oscillation from the current state [m]:
  /// √(x² + ((ẋ + ζω₀x)/ω_d)²), ω_d = ω₀√(1−ζ²).
  [[nodiscard]] double amplitude() const;

 private:
  FrameMode mode_;
  double x_ = 0.0;
  double v_ = 0.0;
};

/// Time-optimal straight move from rest to rest over `distance` [m] along x (bang-bang, or
/// bang-coast-bang when v_max is reached), sampled at `sample_time` [s] from exact integrals of
/// the piecewise-constant acceleration, followed by the moving-average FIR of Eq. 4.36 with
/// `fir_length` samples applied to position, velocity and acceleration alike. `tail` [s] of rest
/// is appended. This is the OTG's output for a straight move from rest (thesis Eq. 5.1/7.4);
/// tests and the study use it as an OTG-independent reference.
[[nodiscard]] std::vector<TrajectoryPoint> straight_move(double distance, double v_max,
                                                         double a_max, int fir_length,
                                                         double sample_time, double tail);

}  // namespace dartcatch::motion
