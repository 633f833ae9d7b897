#include "reference/force_reference.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <limits>
#include <stdexcept>

namespace dartcatch::reference {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Eq. 3.2 (phase1 = false) or min ½‖Jᵀτ + f_d‖² over the box (phase1 = true).
class ForceNlp : public Ipopt::TNLP {
 public:
  ForceNlp(const Jacobian& J, const Wrench& f, const ReferenceBounds& b, bool phase1)
      : J_(J), f_(f), b_(b), phase1_(phase1) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = kNumCables;
    m = phase1_ ? 0 : kPoseDim;
    nnz_jac_g = phase1_ ? 0 : kPoseDim * kNumCables;
    nnz_h_lag = phase1_ ? kNumCables * (kNumCables + 1) / 2 : kNumCables;
    index_style = TNLP::C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = b_.tau_min[i];
      x_u[i] = b_.tau_max[i];
    }
    for (Index k = 0; k < m; ++k) g_l[k] = g_u[k] = -f_[k];  // Jᵀτ = −f_d
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = 0.5 * (b_.tau_min[i] + b_.tau_max[i]);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    const CableVector t = Eigen::Map<const CableVector>(x);
    obj = phase1_ ? 0.5 * (J_.transpose() * t + f_).squaredNorm()
                  : 0.5 * (t - b_.tau_d).squaredNorm();
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    const CableVector t = Eigen::Map<const CableVector>(x);
    Eigen::Map<CableVector> out(g);
    if (phase1_)
      out = J_ * (J_.transpose() * t + f_);
    else
      out = t - b_.tau_d;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const CableVector t = Eigen::Map<const CableVector>(x);
    const Vec3 v = J_.transpose() * t;
    for (Index k = 0; k < m; ++k) g[k] = v[k];
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (phase1_) return true;  // no constraints
    Index e = 0;
    for (Index k = 0; k < kPoseDim; ++k) {
      for (Index i = 0; i < kNumCables; ++i, ++e) {
        if (values == nullptr) {
          iRow[e] = k;
          jCol[e] = i;
        } else {
          values[e] = J_(i, k);
        }
      }
    }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    Index e = 0;
    if (phase1_) {
      const Eigen::Matrix<double, kNumCables, kNumCables> H = J_ * J_.transpose();
      for (Index i = 0; i < kNumCables; ++i) {
        for (Index j = 0; j <= i; ++j, ++e) {
          if (values == nullptr) {
            iRow[e] = i;
            jCol[e] = j;
          } else {
            values[e] = obj_factor * H(i, j);
          }
        }
      }
      return true;
    }
    for (Index i = 0; i < kNumCables; ++i, ++e) {
      if (values == nullptr) {
        iRow[e] = i;
        jCol[e] = i;
      } else {
        values[e] = obj_factor;
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const CableVector>(x);
    obj_ = obj;
  }

  CableVector x_ = CableVector::Zero();
  double obj_ = 0.0;

 private:
  Jacobian J_;
  Wrench f_;
  ReferenceBounds b_;
  bool phase1_;
};

}  // namespace

struct IpoptForceSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

IpoptForceSolver::IpoptForceSolver(double tol) : impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetNumericValue("tol", tol);
  o.SetNumericValue("constr_viol_tol", tol);
  o.SetNumericValue("bound_relax_factor", 0.0);
  o.SetStringValue("honor_original_bounds", "yes");
  o.SetStringValue("hessian_constant", "yes");
  o.SetStringValue("jac_c_constant", "yes");
  o.SetStringValue("mehrotra_algorithm", "yes");  // convex QP: predictor-corrector
  o.SetIntegerValue("max_iter", 500);
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  if (impl_->app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("IPOPT could not be initialised");
  }
}

IpoptForceSolver::~IpoptForceSolver() = default;

ReferenceResult IpoptForceSolver::solve(const Jacobian& J, const Wrench& f_d,
                                        const ReferenceBounds& b) {
  Ipopt::SmartPtr<ForceNlp> nlp = new ForceNlp(J, f_d, b, false);
  const Ipopt::ApplicationReturnStatus st = impl_->app->OptimizeTNLP(nlp);
  ReferenceResult r;
  r.ipopt_status = static_cast<int>(st);
  r.tau = nlp->x_;
  r.objective = nlp->obj_;
  r.iterations =
      Ipopt::IsValid(impl_->app->Statistics()) ? impl_->app->Statistics()->IterationCount() : 0;
  const double scale = (b.tau_max - b.tau_min).maxCoeff();
  const bool in_box = ((r.tau - b.tau_min).array() >= -1e-7 * scale).all() &&
                      ((b.tau_max - r.tau).array() >= -1e-7 * scale).all();
  const double resid = (J.transpose() * r.tau + f_d).norm();
  if ((st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level) && in_box &&
      resid <= 1e-7 * std::max(1.0, f_d.norm())) {
    r.status = ReferenceStatus::kSolved;
  } else if (st == Ipopt::Infeasible_Problem_Detected) {
    r.status = ReferenceStatus::kInfeasible;
  }
  return r;
}

ReferenceResult IpoptForceSolver::phase1(const Jacobian& J, const Wrench& f_d,
                                         const ReferenceBounds& b) {
  Ipopt::SmartPtr<ForceNlp> nlp = new ForceNlp(J, f_d, b, true);
  const Ipopt::ApplicationReturnStatus st = impl_->app->OptimizeTNLP(nlp);
  ReferenceResult r;
  r.ipopt_status = static_cast<int>(st);
  r.tau = nlp->x_;
  r.objective = (J.transpose() * r.tau + f_d).norm();
  r.iterations =
      Ipopt::IsValid(impl_->app->Statistics()) ? impl_->app->Statistics()->IterationCount() : 0;
  r.status = (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level)
                 ? ReferenceStatus::kSolved
                 : ReferenceStatus::kFailed;
  return r;
}

ReferenceResult enumerate_kkt(const Jacobian& J, const Wrench& f_d, const ReferenceBounds& b,
                              double tol) {
  ReferenceResult best;
  best.status = ReferenceStatus::kInfeasible;
  best.objective = std::numeric_limits<double>::infinity();
  int pattern[kNumCables];
  for (int code = 0; code < 729; ++code) {  // 3⁶ patterns: 0 = at τ_min, 1 = free, 2 = at τ_max
    int c = code;
    int n_free = 0;
    for (int i = 0; i < kNumCables; ++i) {
      pattern[i] = c % 3;
      c /= 3;
      n_free += pattern[i] == 1;
    }
    if (n_free < kPoseDim) continue;
    ++best.iterations;
    Jacobian JF = Jacobian::Zero();
    CableVector tau = CableVector::Zero();
    for (int i = 0; i < kNumCables; ++i) {
      if (pattern[i] == 1)
        JF.row(i) = J.row(i);
      else
        tau[i] = pattern[i] == 0 ? b.tau_min[i] : b.tau_max[i];
    }
    // Free cables: min ‖τ_F − τ_d,F‖ s.t. J_Fᵀ τ_F = −f_d − J_Bᵀ τ_B: τ_F = τ_d,F + J_F λ.
    const Vec3 rhs = -f_d - J.transpose() * tau;
    CableVector td = CableVector::Zero();
    for (int i = 0; i < kNumCables; ++i) td[i] = pattern[i] == 1 ? b.tau_d[i] : 0.0;
    const Matrix3 G = JF.transpose() * JF;
    const Eigen::LDLT<Matrix3> ldlt(G);
    if (ldlt.info() != Eigen::Success || std::abs(G.determinant()) < 1e-14 * std::pow(G.trace(), 3))
      continue;
    const Vec3 lambda = ldlt.solve(rhs - JF.transpose() * td);
    const CableVector full = b.tau_d + J * lambda;  // τ_d + J λ for every cable
    bool kkt = true;
    for (int i = 0; i < kNumCables && kkt; ++i) {
      if (pattern[i] == 1) {
        tau[i] = full[i];
        kkt = full[i] >= b.tau_min[i] - tol && full[i] <= b.tau_max[i] + tol;
      } else if (pattern[i] == 0) {
        kkt = full[i] <= b.tau_min[i] + tol;  // multiplier of τ ≥ τ_min non-negative
      } else {
        kkt = full[i] >= b.tau_max[i] - tol;
      }
    }
    if (!kkt) continue;
    const double obj = 0.5 * (tau - b.tau_d).squaredNorm();
    if (obj < best.objective) {
      best.objective = obj;
      best.tau = tau;
      best.status = ReferenceStatus::kSolved;
    }
  }
  return best;
}

}  // namespace dartcatch::reference
