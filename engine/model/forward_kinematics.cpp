#include "model/forward_kinematics.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace dartcatch::model {

FkResult forward_kinematics(const CableRobot& robot, const CableVector& q, Pose& x,
                            const FkOptions& options) {
  FkResult res{FkStatus::kInfeasible, 0, 0.0};
  if (!q.allFinite() || !x.allFinite()) return res;
  CableVector l;
  Jacobian J;
  if (robot.inverse_kinematics(x, l, &J) != PoseStatus::kOk) return res;
  CableVector e = l - q;
  double cost = e.squaredNorm();
  double mu = 1e-9;  // LM damping, relative to the diagonal of JᵀJ
  res.status = FkStatus::kMaxIterations;
  for (int it = 0; it < options.max_iterations; ++it) {
    res.iterations = it + 1;
    const Matrix3 JtJ = J.transpose() * J;
    const Vec3 g = J.transpose() * e;
    Matrix3 A = JtJ;
    A.diagonal() *= (1.0 + mu);
    const Pose step = -A.ldlt().solve(g);
    if (step.norm() < options.step_tolerance) {  // Gauss–Newton step below resolution: done
      res.status = FkStatus::kConverged;
      break;
    }
    const Pose x_try = x + step;
    CableVector l_try;
    Jacobian J_try;
    if (robot.inverse_kinematics(x_try, l_try, &J_try) == PoseStatus::kOk) {
      const CableVector e_try = l_try - q;
      const double cost_try = e_try.squaredNorm();
      if (cost_try <= cost) {
        x = x_try;
        e = e_try;
        J = J_try;
        cost = cost_try;
        mu = std::max(mu * 0.1, 1e-12);
        continue;
      }
    }
    mu = mu < 1e-6 ? 1e-3 : mu * 10.0;  // rejected step: damp harder
    if (mu > 1e8) {
      res.status = FkStatus::kConverged;  // no further descent possible: at the minimum
      break;
    }
  }
  res.residual_rms = std::sqrt(cost / kNumCables);
  return res;
}

}  // namespace dartcatch::model
