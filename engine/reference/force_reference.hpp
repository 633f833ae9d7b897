#pragma once
// Offline reference solutions of the cable force distribution (thesis Eq. 3.2), independent of
// control/force_distribution.*: used by tests/reference to check the real-time solvers.
// Not real-time code (allocates, IPOPT).
//
//  - IpoptForceSolver: Eq. 3.2 as a dense NLP for IPOPT 3.11 (TNLP API), and the phase-1 problem
//    min ½‖J_ikᵀ τ + f_d‖² over the box, whose optimum is the distance of f_d to the producible
//    wrench set (0 ⇔ feasible).
//  - enumerate_kkt(): brute force over all 3⁶ = 729 patterns (each cable at τ_min, free or at
//    τ_max) in cable space; returns the pattern whose equality-constrained least-squares solution
//    satisfies the KKT conditions of Eq. 3.2 (unique optimum of a strictly convex QP).

#include <memory>

#include "common/types.hpp"

namespace dartcatch::reference {

struct ReferenceBounds {
  CableVector tau_min, tau_max, tau_d;  ///< [N]
};

enum class ReferenceStatus { kSolved, kInfeasible, kFailed };

struct ReferenceResult {
  ReferenceStatus status = ReferenceStatus::kFailed;
  CableVector tau = CableVector::Zero();  ///< [N]
  double objective = 0.0;                 ///< ½‖τ − τ_d‖² or the phase-1 value
  int iterations = 0;
  int ipopt_status = 0;  ///< Ipopt::ApplicationReturnStatus
};

class IpoptForceSolver {
 public:
  /// tol: IPOPT's `tol` (e.g. 1e-12). Bounds are not relaxed (bound_relax_factor = 0).
  explicit IpoptForceSolver(double tol = 1e-12);
  ~IpoptForceSolver();
  IpoptForceSolver(const IpoptForceSolver&) = delete;
  IpoptForceSolver& operator=(const IpoptForceSolver&) = delete;

  /// Eq. 3.2. kSolved only if IPOPT converged AND the result meets the bounds and −J_ikᵀτ = f_d
  /// to 1e-7 relative; kInfeasible if IPOPT detected local infeasibility.
  [[nodiscard]] ReferenceResult solve(const Jacobian& J, const Wrench& f_d,
                                      const ReferenceBounds& b);
  /// min ½‖J_ikᵀ τ + f_d‖² s.t. τ_min ≤ τ ≤ τ_max; returns ‖J_ikᵀ τ + f_d‖ [N, N·m] at the
  /// optimum in `objective` (status kSolved) — the distance of f_d to the producible set.
  [[nodiscard]] ReferenceResult phase1(const Jacobian& J, const Wrench& f_d,
                                       const ReferenceBounds& b);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Brute-force KKT enumeration (patterns with ≥ 3 free cables; the optimum of a generic instance
/// has at most 3 cables at a limit). kInfeasible if no pattern satisfies the KKT conditions
/// within `tol` [N].
[[nodiscard]] ReferenceResult enumerate_kkt(const Jacobian& J, const Wrench& f_d,
                                            const ReferenceBounds& b, double tol = 1e-7);

}  // namespace dartcatch::reference
