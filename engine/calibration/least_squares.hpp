#pragma once
// Levenberg–Marquardt for small dense nonlinear least-squares problems (the damped-oscillation
// fit of the frame step, Eq. 5.5): minimise ½‖r(x)‖² over x ∈ ℝⁿ, r ∈ ℝᵐ, m ≥ n.
//
// Why our own and not Eigen's unsupported LevenbergMarquardt: the dart fit (dart_fit.hpp) needs
// the same damping and acceptance rules on a block-arrow problem (ten states per flight plus
// three shared constants) that a dense solver would turn into a 36 000 × 400 Jacobian; keeping
// both solvers in this folder, each under 100 lines, with one set of rules (Marquardt's
// diagonal scaling, gain-ratio acceptance, Nielsen's λ update) is clearer than one dense
// third-party solver plus a hand-written sparse one.
//
// Offline: allocates, not real-time safe.

#include <Eigen/Dense>
#include <functional>

namespace dartcatch::calibration {

/// Residuals r(x) (dim m) and, when `jacobian` is non-null, ∂r/∂x (m × n). Returns false when
/// r cannot be evaluated at x (the step is then rejected as if it increased the cost).
using ResidualFunction =
    std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd* jacobian)>;

struct LmOptions {
  int max_iterations = 200;
  double initial_damping = 1e-3;      ///< λ₀ of the scaled damping λ diag(JᵀJ) [1]
  double gradient_tolerance = 1e-10;  ///< stop when ‖Jᵀr‖∞ ≤ this · (1 + cost) [1]
  double step_tolerance = 1e-10;      ///< stop when ‖δ‖ ≤ this · (‖x‖ + this) [1]
  double cost_tolerance = 1e-14;      ///< stop when the relative cost decrease is below [1]
};

enum class LmStatus {
  kConverged,      ///< one of the tolerances was met
  kMaxIterations,  ///< max_iterations without meeting a tolerance
  kFailed,         ///< r could not be evaluated at the start, or JᵀJ became singular
};
[[nodiscard]] const char* to_string(LmStatus s);

/// Damping update after a step with gain ratio ϱ (actual / predicted decrease), Nielsen (1999):
/// accepted steps shrink λ by max(1/3, 1 − (2ϱ − 1)³), rejected ones grow it by ν (doubling).
struct DampingState {
  double lambda = 0.0;
  double nu = 2.0;
  void accept(double rho);
  void reject();
};

struct LmResult {
  LmStatus status = LmStatus::kFailed;
  Eigen::VectorXd x;         ///< the optimum
  Eigen::VectorXd residual;  ///< r(x)
  Eigen::MatrixXd jacobian;  ///< ∂r/∂x at x
  double cost = 0.0;         ///< ½‖r(x)‖²
  int iterations = 0;
  /// σ̂² (JᵀJ)⁻¹ with σ̂² = ‖r‖² / (m − n): the covariance of x under i.i.d. residual noise
  /// (Gauss–Newton linearisation at the optimum); empty when m ≤ n or JᵀJ is singular.
  Eigen::MatrixXd covariance;
};

[[nodiscard]] LmResult levenberg_marquardt(const ResidualFunction& f, const Eigen::VectorXd& x0,
                                           const LmOptions& options = {});

}  // namespace dartcatch::calibration
