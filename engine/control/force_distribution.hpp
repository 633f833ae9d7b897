#pragma once
// Cable force distribution (thesis Sect. 3.1, Eq. 3.2):
//
//   τ* = argmin ‖τ − τ_d‖₂   s.t.  τ_min ≤ τ ≤ τ_max,   f_d = −J_ikᵀ τ
//
// with six cables and three DOF. Three entry points:
//  - closed_form_distribution(): the improved closed-form method (Algorithm 3.1, Pott), read with
//    ERRATA: J_ikᵀ⁺ = J_ik (J_ikᵀ J_ik)⁻¹ (Eq. 3.5), Eq. 3.6 as printed, step 3
//    f_d ← f_d + [J_ikᵀ]_i τ_lim, failure once n_q = n_x and the limits are still violated.
//    At most 4 solves of Eq. 3.6. It can fail although a solution exists (Sect. 3.1.2), and, as the
//    tests show, it can also return a feasible but sub-optimal τ; the result says whether the
//    KKT conditions of Eq. 3.2 hold for the returned τ (`optimal`).
//  - ExactForceSolver: the exact optimum of the strictly convex QP, or a certified
//    "infeasible" (a separating facet normal of the wrench zonotope, model/wrench_feasibility.hpp).
//    Dual active-set method (Goldfarb–Idnani) in the 3-dim null space of J_ikᵀ with a finite
//    enumeration fallback; bounded time (docs/force-distribution.md).
//  - ForceDistributor: closed form first, the exact solver when the closed form fails or its
//    τ is not optimal. What the controller calls.
//
// All solve functions are real-time safe: no allocation, no exceptions, no locks, bounded loops,
// fixed-size Eigen types. Constructors may throw (std::invalid_argument) on bad bounds.

#include <cstdint>

#include "common/types.hpp"
#include "control/controller_params.hpp"
#include "control/force_distribution_params.hpp"

namespace dartcatch::control {

enum class ForceStatus : std::uint8_t {
  kOk = 0,       ///< τ written, τ_min ≤ τ ≤ τ_max and −J_ikᵀ τ = f_d
  kInfeasible,   ///< no τ within the limits produces f_d (or: the method failed); τ untouched
  kInvalidInput  ///< NaN/Inf in J, f_d or bounds, or J_ik rank-deficient; τ untouched
};
enum class ForceMethod : std::uint8_t { kClosedForm = 0, kExact, kNone };

[[nodiscard]] const char* to_string(ForceStatus s);
[[nodiscard]] const char* to_string(ForceMethod m);

struct ForceResult {
  ForceStatus status = ForceStatus::kInvalidInput;
  ForceMethod method = ForceMethod::kNone;  ///< who produced τ (kNone unless kOk)
  /// Closed form: solves of Eq. 3.6 (1..4). Exact: active-set steps (+ candidates evaluated by
  /// the enumeration fallback). Distributor: the sum of both.
  int iterations = 0;
  /// τ satisfies the KKT conditions of Eq. 3.2, i.e. it is the optimum (always for kExact).
  bool optimal = false;
};

/// Per-cable force limits and desired tension [N] (Eq. 3.10 allows one value per cable).
struct CableForceBounds {
  CableVector tau_min;
  CableVector tau_max;
  CableVector tau_d;

  /// The same limits for every cable (Eq. 3.10).
  [[nodiscard]] static CableForceBounds uniform(double tau_min, double tau_max, double tau_d);
  [[nodiscard]] static CableForceBounds uniform(const ForceLimits& limits);
  /// Finite and τ_min ≤ τ_max for every cable (τ_d may lie outside the limits).
  [[nodiscard]] bool valid() const;
};

/// Improved closed-form method, Algorithm 3.1. `tolerance` is relative to max(τ_max − τ_min),
/// used for the bound checks and the KKT check. Real-time safe.
[[nodiscard]] ForceResult closed_form_distribution(const Jacobian& J, const Wrench& f_d,
                                                   const CableForceBounds& bounds, double tolerance,
                                                   CableVector& tau);

/// Diagnostics of ExactForceSolver::solve().
struct ExactInfo {
  /// Wrench-zonotope margin of f_d (model::WrenchZonotope::margin) [N, N·m]: ≥ 0 feasible.
  double margin = 0.0;
  /// If infeasible: unit n with n·f_d > max_τ n·(−J_ikᵀ τ) (infeasibility certificate).
  Vec3 certificate = Vec3::Zero();
  int active_set_steps = 0;    ///< dual active-set steps
  bool used_fallback = false;  ///< the step limit or a degenerate step sent it to the enumeration
  int active_bounds = 0;       ///< number of cables at a limit in the solution
};

/// Exact solver of Eq. 3.2. Real-time safe; worst case max_iterations active-set steps plus one
/// enumeration of the 233 candidate active sets.
class ExactForceSolver {
 public:
  explicit ExactForceSolver(const ExactSolverParams& params);

  [[nodiscard]] ForceResult solve(const Jacobian& J, const Wrench& f_d,
                                  const CableForceBounds& bounds, CableVector& tau,
                                  ExactInfo* info = nullptr) const;

  [[nodiscard]] const ExactSolverParams& params() const { return p_; }

 private:
  ExactSolverParams p_;
};

/// Closed form first, exact solver as fallback (Sect. 3.1, issue 2).
class ForceDistributor {
 public:
  /// Throws std::invalid_argument if the bounds are not valid().
  ForceDistributor(const CableForceBounds& bounds, const ExactSolverParams& exact);
  ForceDistributor(const ForceLimits& limits, const ExactSolverParams& exact);

  /// f_d: desired total wrench [N, N, N·m] (Eq. 3.2); J: J_ik (6×3). On kOk writes τ [N]; on
  /// kInfeasible / kInvalidInput leaves τ untouched (the caller holds its last feasible forces).
  [[nodiscard]] ForceResult solve(const Jacobian& J, const Wrench& f_d, CableVector& tau) const;
  /// The same with this cycle's `bounds` instead of the constructor's (the controller raises
  /// τ_min per cable by the winch-inertia reserve). `bounds` must be valid(). Real-time safe.
  [[nodiscard]] ForceResult solve(const Jacobian& J, const Wrench& f_d,
                                  const CableForceBounds& bounds, CableVector& tau) const;
  /// The two methods alone (tests, maps, benchmarks).
  [[nodiscard]] ForceResult closed_form(const Jacobian& J, const Wrench& f_d,
                                        CableVector& tau) const;
  [[nodiscard]] ForceResult exact(const Jacobian& J, const Wrench& f_d, CableVector& tau,
                                  ExactInfo* info = nullptr) const;

  [[nodiscard]] const CableForceBounds& bounds() const { return bounds_; }

 private:
  CableForceBounds bounds_;
  ExactForceSolver exact_;
};

}  // namespace dartcatch::control
