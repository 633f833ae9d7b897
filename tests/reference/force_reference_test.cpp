// The real-time force distribution solvers (control/force_distribution.hpp) against independent
// references (engine/reference/force_reference.hpp): a brute-force KKT enumeration over all 3⁶
// active-set patterns on 10,000 random cases, and IPOPT 3.11 (tol 1e-12) on 1,000 of them (fewer
// in Debug/sanitizer builds, see kCases).

#include "reference/force_reference.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "control/force_distribution.hpp"
#include "model/wrench_feasibility.hpp"
#include "support/force_cases.hpp"
#include "support/test_config.hpp"

namespace dartcatch::reference {
namespace {

using control::ForceStatus;
using test::ForceCase;

// Cases whose wrench lies within this distance [N, N·m] of the boundary of the producible wrench
// set (|zonotope margin|) are not classified: there "feasible" depends on the tolerances.
constexpr double kBoundaryBand = 1e-6;

// The full sweep in optimised builds; Debug/sanitizer builds (CI's ASan+UBSan job) run a tenth of
// it with IPOPT on every 25th case (every tenth in optimised builds).
#ifdef NDEBUG
constexpr int kCases = 10000;
constexpr int kIpoptStride = 10;
#else
constexpr int kCases = 1000;
constexpr int kIpoptStride = 25;  // IPOPT's allocations are slow under ASan
#endif

using test::describe;

ReferenceBounds ref_bounds(const control::CableForceBounds& b) {
  return {b.tau_min, b.tau_max, b.tau_d};
}

TEST(ForceReference, ExactSolverMatchesKktEnumerationAndIpopt) {
  std::mt19937 rng(424242);
  const control::ExactForceSolver solver(test::shipped_config().force_distribution.exact);
  IpoptForceSolver ipopt(1e-12);
  int feasible = 0, infeasible = 0, boundary = 0, ipopt_checked = 0, ipopt_infeasible = 0;
  int cf_ok = 0, cf_suboptimal = 0, cf_flagged_wrongly = 0;
  long ipopt_iters = 0;
  double worst_rel_enum = 0.0, worst_rel_ipopt = 0.0, ipopt_ms = 0.0;
  for (int k = 0; k < kCases; ++k) {
    const ForceCase c = test::random_force_case(rng, 650.0, 60.0, k % 4 == 3);
    const model::WrenchZonotope Z(c.J, c.bounds.tau_min, c.bounds.tau_max);
    const double margin = Z.margin(c.f_d);
    CableVector tau;
    control::ExactInfo info;
    const control::ForceResult r = solver.solve(c.J, c.f_d, c.bounds, tau, &info);
    ASSERT_NE(r.status, ForceStatus::kInvalidInput) << describe(c);
    if (std::abs(margin) < kBoundaryBand) {
      ++boundary;
      continue;
    }
    const ReferenceResult e = enumerate_kkt(c.J, c.f_d, ref_bounds(c.bounds), 1e-7);
    const bool use_ipopt = k % kIpoptStride == 0;
    if (r.status == ForceStatus::kOk) {
      ++feasible;
      ASSERT_EQ(e.status, ReferenceStatus::kSolved) << "enumeration finds no KKT point\n"
                                                    << describe(c);
      const double rel = (tau - e.tau).norm() / e.tau.norm();
      worst_rel_enum = std::max(worst_rel_enum, rel);
      ASSERT_LT(rel, 1e-6) << "tau = " << tau.transpose() << "\nenum = " << e.tau.transpose()
                           << "\n"
                           << describe(c);
      if (use_ipopt) {
        ++ipopt_checked;
        const auto t0 = std::chrono::steady_clock::now();
        const ReferenceResult ip = ipopt.solve(c.J, c.f_d, ref_bounds(c.bounds));
        ipopt_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                        .count();
        ipopt_iters += ip.iterations;
        ASSERT_EQ(ip.status, ReferenceStatus::kSolved) << "IPOPT status " << ip.ipopt_status << "\n"
                                                       << describe(c);
        const double rel_ip = (tau - ip.tau).norm() / ip.tau.norm();
        worst_rel_ipopt = std::max(worst_rel_ipopt, rel_ip);
        ASSERT_LT(rel_ip, 1e-6) << "tau = " << tau.transpose() << "\nipopt = " << ip.tau.transpose()
                                << "\n"
                                << describe(c);
      }
      // Closed form (Algorithm 3.1): whenever it returns τ, compare with the optimum.
      CableVector t_cf;
      const control::ForceResult cf = control::closed_form_distribution(
          c.J, c.f_d, c.bounds, test::shipped_config().force_distribution.exact.tolerance, t_cf);
      if (cf.status == ForceStatus::kOk) {
        ++cf_ok;
        const bool equal = (t_cf - e.tau).norm() <= 1e-6 * e.tau.norm();
        cf_suboptimal += !equal;
        cf_flagged_wrongly += equal != cf.optimal;
      }
    } else {
      ++infeasible;
      EXPECT_EQ(e.status, ReferenceStatus::kInfeasible) << describe(c);
      if (use_ipopt) {
        ++ipopt_infeasible;
        // Phase 1: the distance of f_d to the producible set, by IPOPT. It is at least the
        // zonotope's separation −margin along the certificate normal.
        const ReferenceResult p1 = ipopt.phase1(c.J, c.f_d, ref_bounds(c.bounds));
        ASSERT_EQ(p1.status, ReferenceStatus::kSolved) << describe(c);
        EXPECT_GT(p1.objective, kBoundaryBand) << describe(c);
        EXPECT_GE(p1.objective, -margin * (1.0 - 1e-6) - 1e-9) << describe(c);
      }
    }
  }
  std::printf(
      "reference: %d feasible, %d infeasible, %d within %.0e of the boundary (skipped)\n"
      "  enumeration: worst relative difference %.3g\n"
      "  IPOPT: %d optimal cases (worst relative difference %.3g, %.2f ms, %.1f iterations per "
      "solve), %d "
      "infeasible cases confirmed by phase 1\n"
      "  closed form: %d successes on feasible cases, %d differ from the optimum, %d with a "
      "wrong optimal flag\n",
      feasible, infeasible, boundary, kBoundaryBand, worst_rel_enum, ipopt_checked, worst_rel_ipopt,
      ipopt_ms / std::max(ipopt_checked, 1),
      static_cast<double>(ipopt_iters) / std::max(ipopt_checked, 1), ipopt_infeasible, cf_ok,
      cf_suboptimal, cf_flagged_wrongly);
  EXPECT_GE(feasible + infeasible, kCases - 10);
  EXPECT_GE(ipopt_checked + ipopt_infeasible, kCases / kIpoptStride - 10);
  EXPECT_GT(ipopt_infeasible, kCases / kIpoptStride / 10);
  EXPECT_EQ(cf_flagged_wrongly, 0);
}

}  // namespace
}  // namespace dartcatch::reference
