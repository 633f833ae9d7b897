#pragma once
// Approximate forward kinematics x̂ = φ̂_fk(q) (Eq. 2.8) as the nonlinear least-squares problem
//   min_x ‖φ_ik(x) − q‖²
// solved by Levenberg–Marquardt with the analytic J_ik. With six cables and three DOF the problem
// is overdetermined, so measured (noisy, inconsistent) lengths still give the best-fit pose.
// Warm-started from the previous cycle's pose it converges in one to three iterations.
// Real-time safe: fixed sizes, bounded iterations, no allocation.

#include <cstdint>

#include "model/cable_robot.hpp"

namespace dartcatch::model {

enum class FkStatus : std::uint8_t {
  kConverged = 0,
  kMaxIterations,  ///< stopped at the iteration bound; pose is the best found
  kInfeasible,     ///< no realisable pose near the start (e.g. NaN lengths)
};

struct FkResult {
  FkStatus status;
  int iterations;
  double residual_rms;  ///< RMS of φ_ik(x̂) − q [m]
};

struct FkOptions {
  int max_iterations = 30;
  double step_tolerance = 1e-11;  ///< stop when the step norm falls below this [m or rad]
};

/// Solves for x̂ starting from `x` (in/out): pass the previous pose to warm start.
[[nodiscard]] FkResult forward_kinematics(const CableRobot& robot, const CableVector& q, Pose& x,
                                          const FkOptions& options = {});

}  // namespace dartcatch::model
