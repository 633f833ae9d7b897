#include "control/force_distribution.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/wrench_feasibility.hpp"

namespace dartcatch::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// J_ik (or the Gram matrix of the free cables) counts as rank-deficient below this ratio of the
// smallest to the largest pivot.
constexpr double kRankRatio = 1e-10;
// A constraint normal whose component outside the span of the active normals is below this
// fraction of its length is treated as linearly dependent (Goldfarb–Idnani "partial step").
constexpr double kDependentSine = 1e-9;

double bound_scale(const CableForceBounds& b) {
  return std::max((b.tau_max - b.tau_min).maxCoeff(), 1.0);
}

// ---- null-space reduction --------------------------------------------------------------------
// τ = τ_p + N z with τ_p the minimiser of ‖τ − τ_d‖ on {−J_ikᵀ τ = f_d} (Eq. 3.6) and N an
// orthonormal basis of null(J_ikᵀ). Since τ_p − τ_d ∈ range(J_ik) ⟂ N, the objective of Eq. 3.2
// becomes ‖τ_p − τ_d‖² + ‖z‖²: Eq. 3.2 is the minimum-norm point of the polytope
// {z : τ_min ≤ τ_p + N z ≤ τ_max} in R³ (6 slabs = 12 half-spaces a_cᵀ z ≥ b_c).
struct Reduced {
  CableVector tau_p;
  Eigen::Matrix<double, kNumCables, kNumCables - kPoseDim> N;
};

bool reduce(const Jacobian& J, const Wrench& f_d, const CableVector& tau_d, Reduced& out) {
  const Eigen::HouseholderQR<Jacobian> qr(J);
  const Jacobian& QR = qr.matrixQR();
  double dmin = kInf;
  double dmax = 0.0;
  for (int i = 0; i < kPoseDim; ++i) {
    dmin = std::min(dmin, std::abs(QR(i, i)));
    dmax = std::max(dmax, std::abs(QR(i, i)));
  }
  if (!(dmin > kRankRatio * dmax)) return false;
  const Eigen::Matrix<double, kNumCables, kNumCables> Q = qr.householderQ();
  const Matrix3 R = QR.topLeftCorner<kPoseDim, kPoseDim>().triangularView<Eigen::Upper>();
  // J = Q₁R ⇒ J (JᵀJ)⁻¹ = Q₁ R⁻ᵀ (Eq. 3.5 with ERRATA), Eq. 3.6: τ_p = τ_d − Q₁R⁻ᵀ(f_d + Jᵀτ_d).
  const Vec3 rhs = f_d + J.transpose() * tau_d;
  const Vec3 y = R.transpose().triangularView<Eigen::Lower>().solve(rhs);
  out.tau_p = tau_d - Q.leftCols<kPoseDim>() * y;
  out.N = Q.rightCols<kNumCables - kPoseDim>();
  return true;
}

// Constraint c = 2·cable + side: side 0 is τ ≥ τ_min (a = N_i, b = τ_min,i − τ_p,i),
// side 1 is τ ≤ τ_max (a = −N_i, b = τ_p,i − τ_max,i).
struct Constraints {
  std::array<Vec3, 2 * kNumCables> a;
  std::array<double, 2 * kNumCables> b;
};

void build_constraints(const Reduced& r, const CableForceBounds& bnd, Constraints& c) {
  for (int i = 0; i < kNumCables; ++i) {
    const Vec3 n = r.N.row(i).transpose();
    c.a[static_cast<std::size_t>(2 * i)] = n;
    c.b[static_cast<std::size_t>(2 * i)] = bnd.tau_min[i] - r.tau_p[i];
    c.a[static_cast<std::size_t>(2 * i + 1)] = -n;
    c.b[static_cast<std::size_t>(2 * i + 1)] = r.tau_p[i] - bnd.tau_max[i];
  }
}

// Orthonormal basis (modified Gram–Schmidt) of up to three normals: A = Qa·Ra.
struct SmallQR {
  std::array<Vec3, kPoseDim> q{};
  Matrix3 R = Matrix3::Zero();
  int k = 0;
  bool ok = true;
};

SmallQR small_qr(const Constraints& c, const std::array<int, kPoseDim>& idx, int k) {
  SmallQR f;
  f.k = k;
  for (int j = 0; j < k; ++j) {
    const Vec3& aj = c.a[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])];
    Vec3 v = aj;
    for (int l = 0; l < j; ++l) {
      f.R(l, j) = f.q[static_cast<std::size_t>(l)].dot(v);
      v -= f.R(l, j) * f.q[static_cast<std::size_t>(l)];
    }
    const double nv = v.norm();
    if (!(nv > kDependentSine * aj.norm())) {
      f.ok = false;
      return f;
    }
    f.R(j, j) = nv;
    f.q[static_cast<std::size_t>(j)] = v / nv;
  }
  return f;
}

// Back-substitution Ra·x = y (upper triangular, k ≤ 3).
void solve_upper(const SmallQR& f, const Vec3& y, Vec3& x) {
  for (int j = f.k - 1; j >= 0; --j) {
    double s = y[j];
    for (int l = j + 1; l < f.k; ++l) s -= f.R(j, l) * x[l];
    x[j] = s / f.R(j, j);
  }
}

bool within_bounds(const CableVector& v, const CableForceBounds& b, double tol) {
  for (int i = 0; i < kNumCables; ++i) {
    if (v[i] < b.tau_min[i] - tol || v[i] > b.tau_max[i] + tol) return false;
  }
  return true;
}

// Finite fallback: the minimum-norm point of the polytope lies in the relative interior of a face
// whose affine hull is cut out by at most 3 linearly independent active constraints (at most one
// per cable), so it is the least-norm solution of a_cᵀ z = b_c over one of the
// Σ_{k≤3} C(6,k)·2^k = 233 candidate sets; the feasible candidate of least norm is the optimum.
bool enumerate_faces(const Reduced& r, const Constraints& c, const CableForceBounds& bnd,
                     double tol, Vec3& z_best, int& evaluated) {
  // Both limits of cable i have the normal ±N_i, so a_cᵀz = b_c reads N_iᵀ z = τ_lim,i − τ_p,i
  // for either side: one factorisation per cable subset serves all 2^k side choices.
  double best = kInf;
  for (unsigned mask = 0; mask < (1u << kNumCables); ++mask) {
    const int k = std::popcount(mask);
    if (k > kPoseDim) continue;
    std::array<int, kPoseDim> cable{};
    std::array<int, kPoseDim> idx{};
    int n = 0;
    for (int i = 0; i < kNumCables; ++i) {
      if ((mask >> i) & 1u) {
        cable[static_cast<std::size_t>(n)] = i;
        idx[static_cast<std::size_t>(n++)] = 2 * i;  // the lower-limit normal N_i
      }
    }
    const SmallQR f = small_qr(c, idx, k);
    if (!f.ok) {
      evaluated += 1 << k;
      continue;
    }
    for (unsigned sides = 0; sides < (1u << k); ++sides) {
      ++evaluated;
      // Least-norm solution of N_jᵀ z = β_j (j ∈ S): z = Qa·Ra⁻ᵀ β, β_j = τ_lim,j − τ_p,j.
      Vec3 y = Vec3::Zero();
      for (int j = 0; j < k; ++j) {
        const int i = cable[static_cast<std::size_t>(j)];
        double s = ((sides >> j) & 1u ? bnd.tau_max[i] : bnd.tau_min[i]) - r.tau_p[i];
        for (int l = 0; l < j; ++l) s -= f.R(l, j) * y[l];
        y[j] = s / f.R(j, j);
      }
      if (y.squaredNorm() >= best) continue;  // ‖z‖ = ‖y‖ (orthonormal Qa)
      Vec3 z = Vec3::Zero();
      for (int j = 0; j < k; ++j) z += y[j] * f.q[static_cast<std::size_t>(j)];
      const CableVector v = r.tau_p + r.N * z;
      if (!within_bounds(v, bnd, tol)) continue;
      best = y.squaredNorm();
      z_best = z;
    }
  }
  return best < kInf;
}

enum class DualResult : std::uint8_t { kOptimal, kStepLimit, kDegenerate };

// Goldfarb–Idnani dual active-set method for min ½‖z‖² s.t. a_cᵀ z ≥ b_c (Hessian = I).
// Starts at the unconstrained optimum z = 0 (the closed-form τ_p of Eq. 3.6), repeatedly adds
// the most violated constraint; partial steps drop constraints whose multiplier reaches zero. The
// dual objective increases monotonically, so no active set repeats (non-degenerate case).
DualResult dual_active_set(const Constraints& c, int max_steps, double tol, Vec3& z, int& steps,
                           int& n_active) {
  z.setZero();
  std::array<int, kPoseDim> act{};
  std::array<double, kPoseDim> u{};
  int k = 0;
  steps = 0;
  while (true) {
    // Most violated constraint (by the largest force violation, as in Algorithm 3.1 step 2).
    int p = -1;
    double worst = tol;
    for (int ci = 0; ci < 2 * kNumCables; ++ci) {
      bool active = false;
      for (int j = 0; j < k; ++j) active = active || act[static_cast<std::size_t>(j)] == ci;
      if (active) continue;
      const double viol =
          c.b[static_cast<std::size_t>(ci)] - c.a[static_cast<std::size_t>(ci)].dot(z);
      if (viol > worst) {
        worst = viol;
        p = ci;
      }
    }
    if (p < 0) {
      n_active = k;
      return DualResult::kOptimal;
    }
    const Vec3& ap = c.a[static_cast<std::size_t>(p)];
    const double bp = c.b[static_cast<std::size_t>(p)];
    double up = 0.0;
    while (true) {
      if (++steps > max_steps) return DualResult::kStepLimit;
      const SmallQR f = small_qr(c, act, k);
      if (!f.ok) return DualResult::kDegenerate;
      Vec3 proj = Vec3::Zero();
      for (int j = 0; j < k; ++j) proj[j] = f.q[static_cast<std::size_t>(j)].dot(ap);
      Vec3 d = ap;
      for (int j = 0; j < k; ++j) d -= proj[j] * f.q[static_cast<std::size_t>(j)];
      Vec3 r = Vec3::Zero();
      solve_upper(f, proj, r);  // a_p = A·r + d
      const double dd = d.squaredNorm();
      const bool dependent = !(std::sqrt(dd) > kDependentSine * ap.norm());
      const double t1 = dependent ? kInf : (bp - ap.dot(z)) / dd;  // full step
      double t2 = kInf;                                            // partial step
      int drop = -1;
      for (int j = 0; j < k; ++j) {
        if (r[j] > 0.0) {
          const double t = u[static_cast<std::size_t>(j)] / r[j];
          if (t < t2) {
            t2 = t;
            drop = j;
          }
        }
      }
      if (t1 == kInf && t2 == kInf) return DualResult::kDegenerate;  // primal infeasible
      const double t = std::min(t1, t2);
      if (!dependent) z += t * d;
      for (int j = 0; j < k; ++j) u[static_cast<std::size_t>(j)] -= t * r[j];
      up += t;
      if (t1 <= t2) {  // constraint p becomes active
        act[static_cast<std::size_t>(k)] = p;
        u[static_cast<std::size_t>(k)] = up;
        ++k;
        break;
      }
      for (int j = drop; j + 1 < k; ++j) {  // drop the blocking constraint
        act[static_cast<std::size_t>(j)] = act[static_cast<std::size_t>(j + 1)];
        u[static_cast<std::size_t>(j)] = u[static_cast<std::size_t>(j + 1)];
      }
      --k;
    }
  }
}

}  // namespace

const char* to_string(ForceStatus s) {
  switch (s) {
    case ForceStatus::kOk:
      return "ok";
    case ForceStatus::kInfeasible:
      return "infeasible";
    case ForceStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

const char* to_string(ForceMethod m) {
  switch (m) {
    case ForceMethod::kClosedForm:
      return "closed form";
    case ForceMethod::kExact:
      return "exact";
    case ForceMethod::kNone:
      return "none";
  }
  return "unknown";
}

CableForceBounds CableForceBounds::uniform(double tau_min, double tau_max, double tau_d) {
  return {CableVector::Constant(tau_min), CableVector::Constant(tau_max),
          CableVector::Constant(tau_d)};
}

CableForceBounds CableForceBounds::uniform(const ForceLimits& l) {
  return uniform(l.tau_min, l.tau_max, l.tau_d);
}

bool CableForceBounds::valid() const {
  return tau_min.allFinite() && tau_max.allFinite() && tau_d.allFinite() &&
         (tau_min.array() <= tau_max.array()).all();
}

// ---- Algorithm 3.1 ------------------------------------------------------------------------------
ForceResult closed_form_distribution(const Jacobian& J, const Wrench& f_d,
                                     const CableForceBounds& bnd, double tolerance,
                                     CableVector& tau) {
  ForceResult res;
  if (!J.allFinite() || !f_d.allFinite() || !bnd.valid()) return res;
  const double tol = tolerance * bound_scale(bnd);
  std::array<bool, kNumCables> fixed{};
  CableVector tau_fixed = CableVector::Zero();
  Wrench f = f_d;
  res.status = ForceStatus::kInfeasible;
  for (int n_q = kNumCables; n_q >= kPoseDim; --n_q) {
    ++res.iterations;
    // Step 1: Eq. 3.6 over the free cables (rows of fixed cables zeroed).
    Jacobian JF = J;
    CableVector td = bnd.tau_d;
    for (int i = 0; i < kNumCables; ++i) {
      if (fixed[static_cast<std::size_t>(i)]) {
        JF.row(i).setZero();
        td[i] = 0.0;
      }
    }
    const Eigen::LLT<Matrix3> llt(JF.transpose() * JF);  // J_ikᵀ J_ik of Eq. 3.5 (ERRATA)
    if (llt.info() != Eigen::Success) return res;
    const Vec3 ld = llt.matrixL().toDenseMatrix().diagonal();
    if (!(ld.minCoeff() > std::sqrt(kRankRatio) * ld.maxCoeff())) return res;
    const Vec3 w = llt.solve(f + JF.transpose() * td);
    const CableVector cand = td - JF * w;  // Eq. 3.6 (zero rows for fixed cables)
    // Step 2: the most violated limit among the free cables.
    int worst_i = -1;
    double worst = tol;
    double lim = 0.0;
    for (int i = 0; i < kNumCables; ++i) {
      if (fixed[static_cast<std::size_t>(i)]) continue;
      if (bnd.tau_min[i] - cand[i] > worst) {
        worst = bnd.tau_min[i] - cand[i];
        worst_i = i;
        lim = bnd.tau_min[i];
      }
      if (cand[i] - bnd.tau_max[i] > worst) {
        worst = cand[i] - bnd.tau_max[i];
        worst_i = i;
        lim = bnd.tau_max[i];
      }
    }
    if (worst_i < 0) {  // feasible solution found
      CableVector out;
      bool kkt = true;
      const CableVector unclamped = bnd.tau_d - J * w;  // τ_d + J_ik λ with λ = −w
      for (int i = 0; i < kNumCables; ++i) {
        if (!fixed[static_cast<std::size_t>(i)]) {
          out[i] = std::clamp(cand[i], bnd.tau_min[i], bnd.tau_max[i]);
          continue;
        }
        out[i] = tau_fixed[i];
        // KKT sign of the bound multiplier: at τ_min the unconstrained value must lie below it.
        if (tau_fixed[i] == bnd.tau_min[i])
          kkt = kkt && unclamped[i] <= bnd.tau_min[i] + tol;
        else
          kkt = kkt && unclamped[i] >= bnd.tau_max[i] - tol;
      }
      tau = out;
      res.status = ForceStatus::kOk;
      res.method = ForceMethod::kClosedForm;
      res.optimal = kkt;
      return res;
    }
    if (n_q == kPoseDim) return res;  // no redundancy left, limits still violated
    // Step 3: fix the cable at its limit and move its wrench to the right-hand side.
    fixed[static_cast<std::size_t>(worst_i)] = true;
    tau_fixed[worst_i] = lim;
    f += J.row(worst_i).transpose() * lim;  // f_d ← f_d + [J_ikᵀ]_i τ_lim
  }
  return res;
}

// ---- exact solver -------------------------------------------------------------------------------
ExactForceSolver::ExactForceSolver(const ExactSolverParams& params) : p_(params) {
  if (p_.max_iterations < 1 || !(p_.tolerance > 0.0)) {
    throw std::invalid_argument("ExactForceSolver: max_iterations ≥ 1 and tolerance > 0 needed");
  }
}

ForceResult ExactForceSolver::solve(const Jacobian& J, const Wrench& f_d,
                                    const CableForceBounds& bnd, CableVector& tau,
                                    ExactInfo* info) const {
  ForceResult res;
  ExactInfo local;
  ExactInfo& inf = info != nullptr ? *info : local;
  inf = ExactInfo{};
  if (!J.allFinite() || !f_d.allFinite() || !bnd.valid()) return res;
  const double tol = p_.tolerance * bound_scale(bnd);

  // Feasibility, exactly: f_d ∈ zonotope −J_ikᵀ [τ_min, τ_max] (model/wrench_feasibility.hpp).
  const model::WrenchZonotope Z(J, bnd.tau_min, bnd.tau_max);
  if (!Z.full_dimensional()) return res;
  inf.margin = Z.margin(f_d, &inf.certificate);
  double row_scale = 0.0;
  for (int i = 0; i < kNumCables; ++i) row_scale = std::max(row_scale, J.row(i).norm());
  if (inf.margin < -tol * row_scale) {
    res.status = ForceStatus::kInfeasible;
    return res;
  }
  inf.certificate.setZero();

  Reduced r;
  if (!reduce(J, f_d, bnd.tau_d, r)) return res;
  Constraints c;
  build_constraints(r, bnd, c);
  Vec3 z;
  int steps = 0;
  int n_active = 0;
  const DualResult dr = dual_active_set(c, p_.max_iterations, tol, z, steps, n_active);
  res.iterations = steps;
  inf.active_set_steps = steps;
  CableVector v = r.tau_p + r.N * z;
  if (dr != DualResult::kOptimal || !within_bounds(v, bnd, tol)) {
    inf.used_fallback = true;
    int evaluated = 0;
    const bool found = enumerate_faces(r, c, bnd, tol, z, evaluated);
    res.iterations += evaluated;
    if (!found) {  // only within the tolerance band of the feasibility boundary
      res.status = ForceStatus::kInfeasible;
      return res;
    }
    v = r.tau_p + r.N * z;
  }
  int at_bound = 0;
  for (int i = 0; i < kNumCables; ++i) {
    if (v[i] <= bnd.tau_min[i] + tol || v[i] >= bnd.tau_max[i] - tol) ++at_bound;
    v[i] = std::clamp(v[i], bnd.tau_min[i], bnd.tau_max[i]);
  }
  inf.active_bounds = at_bound;
  tau = v;
  res.status = ForceStatus::kOk;
  res.method = ForceMethod::kExact;
  res.optimal = true;
  return res;
}

// ---- combined -----------------------------------------------------------------------------------
ForceDistributor::ForceDistributor(const CableForceBounds& bounds, const ExactSolverParams& exact)
    : bounds_(bounds), exact_(exact) {
  if (!bounds_.valid()) {
    throw std::invalid_argument("ForceDistributor: bounds must be finite with τ_min ≤ τ_max");
  }
}

ForceDistributor::ForceDistributor(const ForceLimits& limits, const ExactSolverParams& exact)
    : ForceDistributor(CableForceBounds::uniform(limits), exact) {}

ForceResult ForceDistributor::closed_form(const Jacobian& J, const Wrench& f_d,
                                          CableVector& tau) const {
  return closed_form_distribution(J, f_d, bounds_, exact_.params().tolerance, tau);
}

ForceResult ForceDistributor::exact(const Jacobian& J, const Wrench& f_d, CableVector& tau,
                                    ExactInfo* info) const {
  return exact_.solve(J, f_d, bounds_, tau, info);
}

ForceResult ForceDistributor::solve(const Jacobian& J, const Wrench& f_d, CableVector& tau) const {
  return solve(J, f_d, bounds_, tau);
}

ForceResult ForceDistributor::solve(const Jacobian& J, const Wrench& f_d,
                                    const CableForceBounds& bounds, CableVector& tau) const {
  CableVector t;
  const double tol = exact_.params().tolerance;
  const ForceResult cf = closed_form_distribution(J, f_d, bounds, tol, t);
  if (cf.status == ForceStatus::kInvalidInput) return cf;
  if (cf.status == ForceStatus::kOk && cf.optimal) {
    tau = t;
    return cf;
  }
  ForceResult ex = exact_.solve(J, f_d, bounds, tau);
  ex.iterations += cf.iterations;
  return ex;
}

}  // namespace dartcatch::control
