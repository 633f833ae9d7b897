#pragma once
// The latency step of commissioning (docs/commissioning.md): the cameras' clock against the
// engine's. During shaped test moves in y (the frame's mode is sideways in x, so y carries no
// frame vibration) the board the cameras see, at the capture times the cameras report, is the
// forward kinematics x̂ of the encoders shifted by the clock offset τ:
//
//   y_seen(t_j) ≈ ŷ(t_j − τ) + c,
//
// c the constant offset of registration and mounting. τ minimises the sum of squares (ŷ linearly
// interpolated between control cycles; c the mean for each τ): a scan over ±max_offset in
// 0.1 ms steps, refined by a parabola through the best three. ŷ at a time is searched among the
// cycles' samples (a robot's cycles are not evenly spaced: late and skipped ones). Its 95 %
// interval is 1.96 σ̂ / √(Σ ŷ'(t_j − τ)²), the Gauss–Newton linearisation.
//
// Offline: allocates, not real-time safe.

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/commissioning_rig.hpp"
#include "config/config.hpp"
#include "sim/world.hpp"

namespace dartcatch::calibration {

struct ClockOffsetOptions {
  double distance = 0.1;     ///< the test moves: home ± this in y [m]
  int cycles = 2;            ///< back-and-forth moves [1]
  double max_offset = 0.02;  ///< |τ| searched [s]
  double min_speed = 0.05;   ///< the board's RMS speed over the record must exceed this [m/s]
  double min_seen = 0.5;     ///< every board marker in this fraction of the fits [1]
};

struct ClockOffsetResult {
  bool ok = false;
  std::string message;
  double offset = 0.0;       ///< τ, added to the configured clock_offset [s]
  double offset_ci95 = 0.0;  ///< [s]
  double rms = 0.0;          ///< residual RMS at τ [m]
  double rms_at_zero = 0.0;  ///< … at τ = 0 [m]
  double speed_rms = 0.0;    ///< RMS of ŷ' at the frames [m/s]
  int frames = 0;
  /// The scan (the fit shown as a plot): residual RMS [m] at each offset τ [s] searched.
  std::vector<double> scan_offset, scan_rms;
};

/// Records the test moves (enable, the moves in y about home, back home).
[[nodiscard]] Recording record_clock_test_moves(CommissioningRig& rig, const config::Config& config,
                                                const ClockOffsetOptions& options);

/// τ from a recording (frames through camera.yaml's registration, its clock_offset included: τ
/// is what remains).
[[nodiscard]] ClockOffsetResult identify_clock_offset(const config::Config& config,
                                                      const Recording& rec,
                                                      const ClockOffsetOptions& options);

}  // namespace dartcatch::calibration
