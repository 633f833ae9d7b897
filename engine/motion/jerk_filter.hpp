#pragma once
// Jerk-limiting filters of thesis Sect. 4.3.3 (Step 3 of Algorithm 4.1).
//
// One scalar LTI filter H with DC gain 1 is applied channel by channel to the whole unfiltered
// sample (r̂, v̂, â) of all three DOF (9 channels). Because H is linear and shift-invariant and
// the unfiltered samples obey r̂[k+1] = r̂[k] + v̂[k] T_s + ½ â[k] T_s², v̂[k+1] = v̂[k] + â[k] T_s
// (Eq. 4.4/4.5), the filtered samples obey exactly the same recurrences: filtering all three is
// the same as filtering â and integrating (thesis Sect. 4.4.4). We filter all three because
//  * the filtered position is then H applied to r̂, so it converges to the set-point by the DC
//    gain alone — no integration drift, whatever rounding happened on the way;
//  * once the filter is settled its output is snapped to its input exactly (finite for the FIR
//    after N equal samples; for the IIR when every state is within 1e-12 of the input).
//
//  FIR (Eq. 4.36/4.37): moving average of N = ⌈a_max / (j_step T_s)⌉ samples.
//  IIR (Eq. 4.38): G(s) = (−p)ⁿ / (s − p)ⁿ, a chain of n equal first-order lags, discretised
//       exactly for a zero-order-held input (ZOH): z[k] = Φ z[k−1] + Γ u[k], y[k] = zₙ[k], with
//       Φ = e^{A T_s} and Γ = A⁻¹(Φ − I)B in closed form. The output is the continuous filter's
//       response at the END of the hold interval of u[k] (one sample ahead of the textbook ZOH
//       output), so that, like the FIR, the output reacts in the same cycle.
// Both impulse responses are non-negative and sum to 1, so ‖filtered‖ ≤ max ‖unfiltered‖ for
// velocity and acceleration: the OTG limits survive filtering.

#include <Eigen/Core>
#include <vector>

#include "motion/trajectory.hpp"

namespace dartcatch::motion {

inline constexpr int kMaxFirLength = 2048;  ///< capacity of the FIR buffer (256 ms at 8 kHz)
inline constexpr int kMaxIirOrder = 8;
/// Settling tolerance of the IIR filter [m], [m/s], [m/s²] (and rad): below it, snap.
inline constexpr double kIirSettleTolerance = 1e-12;

/// Pre-computed filter data (fixed size, no heap): built outside the real-time loop.
struct JerkFilterCoefficients {
  JerkFilterType type = JerkFilterType::kNone;
  int fir_length = 1;  ///< N
  int iir_order = 0;   ///< n
  Eigen::Matrix<double, kMaxIirOrder, kMaxIirOrder> phi =
      Eigen::Matrix<double, kMaxIirOrder, kMaxIirOrder>::Zero();  ///< Φ (n×n used)
  Eigen::Matrix<double, kMaxIirOrder, 1> gamma =
      Eigen::Matrix<double, kMaxIirOrder, 1>::Zero();  ///< Γ
  /// Steady-state filter states for the unit polynomial inputs u[k] = 1, k, k² (k ≤ 0), seen at
  /// k = 0: used by reset() to start from a moving state. Columns 0..2.
  Eigen::Matrix<double, kMaxIirOrder, 3> steady = Eigen::Matrix<double, kMaxIirOrder, 3>::Zero();
  /// Output at k = 0 for u[k] = k and u[k] = k² (the filter's first and second moments with
  /// sign): FIR −(N−1)/2 and (N−1)(2N−1)/6.
  double gain_k = 0.0;
  double gain_k2 = 0.0;
};

/// FIR length of Eq. 4.36 with a guard against rounding (30 / (3000 · 1/8000) must give 80, not
/// 81). Throws std::invalid_argument if it is outside [1, kMaxFirLength].
[[nodiscard]] int compute_fir_length(double a_max, double jerk_step, double sample_time);

/// Builds the coefficients for `params` (validated by validate_motion_params). Not real-time safe
/// only because it may throw.
[[nodiscard]] JerkFilterCoefficients make_jerk_filter_coefficients(const MotionParams& params);

class JerkFilter {
 public:
  /// Allocates the FIR buffer for kMaxFirLength samples. Not real-time safe.
  JerkFilter();

  /// Switches to new coefficients and fills the memory with the rest state `rest`.
  /// Real-time safe (bounded O(kMaxFirLength) loop, no allocation).
  void configure(const JerkFilterCoefficients& coefficients, const TrajectoryPoint& rest);

  /// Sets the memory so that the filter output at this sample equals `output` and the inputs
  /// were a constant-acceleration past; returns that current unfiltered input (r̂, v̂, â)[0].
  /// Real-time safe.
  [[nodiscard]] TrajectoryPoint reset_to_output(const TrajectoryPoint& output, double sample_time);

  /// Filters one unfiltered sample. Real-time safe: no allocation, O(N) (FIR) or O(n²) (IIR).
  void step(const TrajectoryPoint& in, TrajectoryPoint& out);

  /// True when the last output equals the last input exactly (the filter has settled).
  [[nodiscard]] bool settled() const { return settled_; }
  [[nodiscard]] const JerkFilterCoefficients& coefficients() const { return c_; }

 private:
  using Sample = Eigen::Matrix<double, 9, 1>;  ///< [r̂ (3), v̂ (3), â (3)]
  static Sample pack(const TrajectoryPoint& p);
  static void unpack(const Sample& s, TrajectoryPoint& p);

  JerkFilterCoefficients c_;
  std::vector<Sample> fir_;  ///< ring buffer, size kMaxFirLength, N entries used
  int fir_head_ = 0;         ///< index of the newest sample
  int equal_inputs_ = 0;     ///< consecutive identical inputs (FIR settling, exact)
  Eigen::Matrix<double, kMaxIirOrder, 9> iir_ = Eigen::Matrix<double, kMaxIirOrder, 9>::Zero();
  Sample last_in_ = Sample::Zero();
  bool settled_ = true;
};

}  // namespace dartcatch::motion
