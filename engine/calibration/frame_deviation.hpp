#pragma once
// The signal of the frame step (thesis Sect. 7.3): the board pose the cameras measure minus the
// pose the forward kinematics computes from the encoders. The encoders see the end effector
// relative to the frame, the cameras relative to the ground, so after a test move their
// difference in x is the frame's sideways oscillation (the elastic plant's x-mode), which
// fit_damped_oscillation (oscillation_fit.hpp, Eq. 5.5) turns into f₀ and ζ.
//
// Offline: allocates.

#include <string>
#include <vector>

#include "common/types.hpp"

namespace dartcatch::calibration {

/// A pose at a time: a camera frame's measured board pose, or a control cycle's x̂.
struct PoseSample {
  double time = 0.0;         ///< [s], one clock for both series
  Pose pose = Pose::Zero();  ///< [m, m, rad]
};

struct DeviationSeries {
  std::vector<double> x;  ///< measured x − forward-kinematics x on a uniform grid [m]
  double rate = 0.0;      ///< [Hz]
  std::string message;    ///< why the series is empty, if it is
};

/// x(t_k) of measured − fk on t_k = start + k / rate while both series cover t_k, each linearly
/// interpolated (times ascending). Refuses (empty, message) a gap in `measured` longer than
/// `max_gap` [s] (frames where the board's markers were not seen) inside the window.
[[nodiscard]] DeviationSeries deviation_series(const std::vector<PoseSample>& measured,
                                               const std::vector<PoseSample>& fk, double start,
                                               double rate, double max_gap);

}  // namespace dartcatch::calibration
