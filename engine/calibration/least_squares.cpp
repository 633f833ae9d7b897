#include "calibration/least_squares.hpp"

#include <algorithm>
#include <cmath>

namespace dartcatch::calibration {

const char* to_string(LmStatus s) {
  switch (s) {
    case LmStatus::kConverged:
      return "converged";
    case LmStatus::kMaxIterations:
      return "maximum iterations reached";
    case LmStatus::kFailed:
      return "failed";
  }
  return "?";
}

void DampingState::accept(double rho) {
  const double t = 2.0 * rho - 1.0;
  lambda *= std::max(1.0 / 3.0, 1.0 - t * t * t);
  nu = 2.0;
}

void DampingState::reject() {
  lambda *= nu;
  nu *= 2.0;
}

LmResult levenberg_marquardt(const ResidualFunction& f, const Eigen::VectorXd& x0,
                             const LmOptions& o) {
  LmResult res;
  res.x = x0;
  if (!f(res.x, res.residual, &res.jacobian)) return res;
  res.cost = 0.5 * res.residual.squaredNorm();
  const Eigen::Index n = x0.size(), m = res.residual.size();
  Eigen::MatrixXd A = res.jacobian.transpose() * res.jacobian;
  Eigen::VectorXd g = res.jacobian.transpose() * res.residual;
  DampingState damping{o.initial_damping};
  Eigen::VectorXd r_new;
  Eigen::MatrixXd J_new;
  res.status = LmStatus::kMaxIterations;
  for (res.iterations = 0; res.iterations < o.max_iterations; ++res.iterations) {
    if (g.lpNorm<Eigen::Infinity>() <= o.gradient_tolerance * (1.0 + res.cost)) {
      res.status = LmStatus::kConverged;
      break;
    }
    // Marquardt: (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr, scale-invariant in the parameters.
    Eigen::MatrixXd H = A;
    H.diagonal() += damping.lambda * A.diagonal().cwiseMax(1e-12 * A.diagonal().maxCoeff());
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    if (ldlt.info() != Eigen::Success) {
      res.status = LmStatus::kFailed;
      break;
    }
    const Eigen::VectorXd step = ldlt.solve(-g);
    if (step.norm() <= o.step_tolerance * (res.x.norm() + o.step_tolerance)) {
      res.status = LmStatus::kConverged;
      break;
    }
    const Eigen::VectorXd x_new = res.x + step;
    const double predicted = -(step.dot(g) + 0.5 * step.dot(A * step));
    if (f(x_new, r_new, &J_new) && r_new.allFinite()) {
      const double cost_new = 0.5 * r_new.squaredNorm();
      const double rho = predicted > 0.0 ? (res.cost - cost_new) / predicted : -1.0;
      if (rho > 0.0) {
        const double decrease = (res.cost - cost_new) / std::max(res.cost, 1e-300);
        res.x = x_new;
        res.residual = r_new;
        res.jacobian = J_new;
        res.cost = cost_new;
        A = res.jacobian.transpose() * res.jacobian;
        g = res.jacobian.transpose() * res.residual;
        damping.accept(rho);
        if (decrease < o.cost_tolerance) {
          res.status = LmStatus::kConverged;
          ++res.iterations;
          break;
        }
        continue;
      }
    }
    damping.reject();
  }
  if (m > n) {
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    if (lu.isInvertible()) {
      const double sigma2 = res.residual.squaredNorm() / static_cast<double>(m - n);
      res.covariance = sigma2 * lu.inverse();
    }
  }
  return res;
}

}  // namespace dartcatch::calibration
