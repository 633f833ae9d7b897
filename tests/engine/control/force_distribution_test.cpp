// Cable force distribution (thesis Sect. 3.1, Eq. 3.2–3.6, Algorithm 3.1): closed form, exact
// solver, combined distributor. The cross-check against IPOPT is in tests/reference.

#include "control/force_distribution.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "model/wrench_feasibility.hpp"
#include "support/alloc_counter.hpp"
#include "support/force_cases.hpp"
#include "support/test_config.hpp"

namespace dartcatch::control {
namespace {

using test::ForceCase;

const ExactSolverParams& exact_params() { return test::shipped_config().force_distribution.exact; }

using test::describe;

double objective(const CableVector& tau, const CableForceBounds& b) {
  return 0.5 * (tau - b.tau_d).squaredNorm();
}

// Independent optimality check of Eq. 3.2: τ feasible, and a multiplier λ (least squares over
// the cables strictly inside their limits) satisfies the KKT sign conditions at the limits.
// Returns an empty string if τ is optimal, else the reason.
std::string kkt_violation(const Jacobian& J, const Wrench& f_d, const CableForceBounds& b,
                          const CableVector& tau, double tol) {
  if (((tau - b.tau_min).array() < -tol).any() || ((b.tau_max - tau).array() < -tol).any()) {
    return "bounds violated";
  }
  const double resid = (J.transpose() * tau + f_d).norm();
  if (resid > 1e-8 * std::max(1.0, f_d.norm())) return "wrench residual " + std::to_string(resid);
  Eigen::Matrix<double, kNumCables, kPoseDim> JF = Eigen::Matrix<double, kNumCables, 3>::Zero();
  CableVector rhs = CableVector::Zero();
  int n_free = 0;
  for (int i = 0; i < kNumCables; ++i) {
    if (tau[i] > b.tau_min[i] + tol && tau[i] < b.tau_max[i] - tol) {
      JF.row(i) = J.row(i);
      rhs[i] = tau[i] - b.tau_d[i];
      ++n_free;
    }
  }
  if (n_free < kPoseDim) return "";  // λ not determined by the free cables: not checked here
  const Vec3 lambda = JF.colPivHouseholderQr().solve(rhs);
  if ((JF * lambda - rhs).norm() > 1e-6 * std::max(1.0, rhs.norm())) {
    return "free cables not stationary (τ_F − τ_d,F ∉ range J_F)";
  }
  const CableVector full = b.tau_d + J * lambda;
  for (int i = 0; i < kNumCables; ++i) {
    if (tau[i] <= b.tau_min[i] + tol && full[i] > b.tau_min[i] + 1e-6) {
      return "cable " + std::to_string(i) + " at τ_min with wrong multiplier sign";
    }
    if (tau[i] >= b.tau_max[i] - tol && full[i] < b.tau_max[i] - 1e-6) {
      return "cable " + std::to_string(i) + " at τ_max with wrong multiplier sign";
    }
  }
  return "";
}

TEST(ForceDistribution, HomePoseHoldsGravityWithPseudoinverseSolution) {
  const auto& robot = test::shipped_robot();
  CableVector q;
  Jacobian J;
  ASSERT_EQ(robot.inverse_kinematics(Pose::Zero(), q, &J), model::PoseStatus::kOk);
  const ForceDistributor dist(test::shipped_config().controller.forces, exact_params());
  const Wrench g = robot.gravity_wrench();  // f_d = g holds the EE at rest (Eq. 2.17)
  CableVector tau;
  const ForceResult r = dist.solve(J, g, tau);
  ASSERT_EQ(r.status, ForceStatus::kOk);
  EXPECT_EQ(r.method, ForceMethod::kClosedForm);
  EXPECT_EQ(r.iterations, 1);  // Eq. 3.6 directly within the limits
  // Eq. 3.6 by hand: τ = τ_d − J (JᵀJ)⁻¹ (f_d + Jᵀ τ_d) (ERRATA: J_ikᵀ⁺ = J (JᵀJ)⁻¹).
  const CableVector td = dist.bounds().tau_d;
  const CableVector expect = td - J * (J.transpose() * J).inverse() * (g + J.transpose() * td);
  EXPECT_LT((tau - expect).norm(), 1e-10);
  EXPECT_LT((J.transpose() * tau + g).norm(), 1e-10);  // f = −J_ikᵀ τ (Eq. 2.11)
}

TEST(ForceDistribution, ExactSolverIsOptimalOrCertifiesInfeasibility) {
  std::mt19937 rng(20261213);
  const ExactForceSolver solver(exact_params());
  int feasible = 0, infeasible = 0, fallback = 0, max_steps = 0;
  for (int k = 0; k < 10000; ++k) {
    const ForceCase c = test::random_force_case(rng, 650.0, 60.0, k % 4 == 3);
    CableVector tau = CableVector::Constant(-1.0);
    ExactInfo info;
    const ForceResult r = solver.solve(c.J, c.f_d, c.bounds, tau, &info);
    ASSERT_NE(r.status, ForceStatus::kInvalidInput) << describe(c);
    max_steps = std::max(max_steps, info.active_set_steps);
    fallback += info.used_fallback;
    if (r.status == ForceStatus::kOk) {
      ++feasible;
      EXPECT_EQ(r.method, ForceMethod::kExact);
      const std::string why = kkt_violation(c.J, c.f_d, c.bounds, tau, 1e-7);
      ASSERT_TRUE(why.empty()) << why << "\n" << describe(c);
      EXPECT_GE(info.margin, -1e-6) << describe(c);
    } else {
      ++infeasible;
      EXPECT_EQ(tau, CableVector::Constant(-1.0)) << "τ must stay untouched\n" << describe(c);
      // The certificate: n·f_d exceeds the support of the producible set along n.
      const model::WrenchZonotope Z(c.J, c.bounds.tau_min, c.bounds.tau_max);
      EXPECT_NEAR(info.certificate.norm(), 1.0, 1e-12);
      EXPECT_GT(info.certificate.dot(c.f_d), Z.support(info.certificate)) << describe(c);
    }
  }
  std::printf("exact: %d feasible, %d infeasible, %d enumeration fallbacks, max %d steps\n",
              feasible, infeasible, fallback, max_steps);
  EXPECT_GT(feasible, 2000);  // the sweep exercises both outcomes
  EXPECT_GT(infeasible, 2000);
  EXPECT_EQ(fallback, 0);
  EXPECT_LE(max_steps, exact_params().max_iterations);
}

TEST(ForceDistribution, EnumerationFallbackFindsTheSameOptimum) {
  // With a step limit of 1 every case that needs an active constraint goes to the finite
  // enumeration of the 233 candidate active sets; it must reproduce the active-set optimum.
  std::mt19937 rng(12);
  ExactSolverParams p = exact_params();
  p.max_iterations = 1;
  const ExactForceSolver limited(p);
  const ExactForceSolver solver(exact_params());
  int fallbacks = 0;
  for (int k = 0; k < 1500; ++k) {
    const ForceCase c = test::random_force_case(rng, 650.0, 60.0, k % 2 == 1);
    CableVector t1, t2;
    ExactInfo info;
    const ForceResult a = limited.solve(c.J, c.f_d, c.bounds, t1, &info);
    const ForceResult b = solver.solve(c.J, c.f_d, c.bounds, t2);
    ASSERT_EQ(a.status, b.status) << describe(c);
    if (a.status != ForceStatus::kOk) continue;
    fallbacks += info.used_fallback;
    ASSERT_LT((t1 - t2).norm(), 1e-9 * t2.norm()) << describe(c);
  }
  EXPECT_GT(fallbacks, 250);
}

TEST(ForceDistribution, ClosedFormSolutionsAreFeasibleAndItsOptimalFlagIsTruthful) {
  // Thesis Sect. 3.1.2: "if the algorithm finds a solution then this solution is guaranteed to
  // be optimal". Checked here against the exact optimum; the closed form flags a returned τ that
  // fails the KKT conditions (`optimal == false`), and the count of such cases is printed.
  std::mt19937 rng(7);
  const ExactForceSolver solver(exact_params());
  const double tol = exact_params().tolerance;
  int ok = 0, suboptimal = 0, failed_but_feasible = 0, max_iter = 0;
  double worst_gap = 0.0;
  std::string worst_case;
  for (int k = 0; k < 10000; ++k) {
    const ForceCase c = test::random_force_case(rng);
    CableVector t_cf, t_ex;
    const ForceResult cf = closed_form_distribution(c.J, c.f_d, c.bounds, tol, t_cf);
    const ForceResult ex = solver.solve(c.J, c.f_d, c.bounds, t_ex);
    max_iter = std::max(max_iter, cf.iterations);
    ASSERT_LE(cf.iterations, kNumCables - kPoseDim + 1);  // at most 4 solves of Eq. 3.6
    if (cf.status != ForceStatus::kOk) {
      failed_but_feasible += ex.status == ForceStatus::kOk;
      continue;
    }
    ++ok;
    // A closed-form success is feasible, so the exact solver must agree on feasibility.
    ASSERT_EQ(ex.status, ForceStatus::kOk) << describe(c);
    ASSERT_LT((c.J.transpose() * t_cf + c.f_d).norm(), 1e-8) << describe(c);
    ASSERT_TRUE(((t_cf - c.bounds.tau_min).array() >= 0).all()) << describe(c);
    ASSERT_TRUE(((c.bounds.tau_max - t_cf).array() >= 0).all()) << describe(c);
    const double gap = objective(t_cf, c.bounds) - objective(t_ex, c.bounds);
    if (cf.optimal) {
      ASSERT_LT((t_cf - t_ex).norm(), 1e-6 * t_ex.norm()) << describe(c);
    } else {
      ++suboptimal;
      if (gap > worst_gap) {
        std::ostringstream w;
        w << describe(c) << "\n  closed form tau = [" << t_cf.transpose()
          << "]\n  optimum     tau = [" << t_ex.transpose() << "]";
        worst_case = w.str();
      }
      worst_gap = std::max(worst_gap, gap);
      EXPECT_GT(gap, 0.0) << "flagged sub-optimal but not worse than the optimum\n" << describe(c);
    }
  }
  std::printf(
      "closed form: %d successes, %d of them sub-optimal (worst objective gap %.3g N²), "
      "%d feasible cases missed, max %d solves\n",
      ok, suboptimal, worst_gap, failed_but_feasible, max_iter);
  if (!worst_case.empty()) std::printf("worst sub-optimal case: %s\n", worst_case.c_str());
  EXPECT_GT(ok, 1000);
  EXPECT_GT(failed_but_feasible, 0);  // Sect. 3.1.2: it can fail although a solution exists
  // Against Sect. 3.1.2: a returned τ can be feasible but not optimal (docs/force-distribution.md).
  EXPECT_GT(suboptimal, 0);
}

TEST(ForceDistribution, DistributorAlwaysReturnsTheOptimum) {
  std::mt19937 rng(99);
  const ExactForceSolver solver(exact_params());
  int closed = 0, exact = 0, none = 0;
  for (int k = 0; k < 2000; ++k) {
    const ForceCase c = test::random_force_case(rng);
    const ForceDistributor dist(c.bounds, exact_params());
    CableVector t = CableVector::Constant(-3.0), t_ex;
    const ForceResult r = dist.solve(c.J, c.f_d, t);
    const ForceResult ex = solver.solve(c.J, c.f_d, c.bounds, t_ex);
    ASSERT_EQ(r.status, ex.status) << describe(c);
    if (r.status != ForceStatus::kOk) {
      EXPECT_EQ(r.method, ForceMethod::kNone);
      EXPECT_EQ(t, CableVector::Constant(-3.0));
      ++none;
      continue;
    }
    EXPECT_TRUE(r.optimal);
    ASSERT_LT((t - t_ex).norm(), 1e-6 * t_ex.norm()) << describe(c);
    (r.method == ForceMethod::kClosedForm ? closed : exact)++;
  }
  std::printf("distributor: %d closed form, %d exact, %d infeasible\n", closed, exact, none);
  EXPECT_GT(closed, 0);
  EXPECT_GT(exact, 0);
}

// Distance t* from the zonotope centre to its boundary along unit direction w.
double boundary_distance(const model::WrenchZonotope& Z, const Vec3& w) {
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < Z.num_normals(); ++i) {
    const double p = std::abs(Z.normal(i).dot(w));
    if (p > 0.0) t = std::min(t, Z.half_width(Z.normal(i)) / p);
  }
  return t;
}

TEST(ForceDistribution, ClassificationNearTheFeasibilityBoundary) {
  // Wrenches on rays from the centre of the producible set, just inside/outside its boundary
  // (relative offsets 1e-3 and 1e-6): the exact solver must say kOk (with an optimal τ) inside
  // and kInfeasible outside; exactly on the boundary it returns a τ within the tolerance.
  std::mt19937 rng(11);
  std::normal_distribution<double> n01;
  const ExactForceSolver solver(exact_params());
  for (int k = 0; k < 1000; ++k) {
    const ForceCase c = test::random_force_case(rng);
    const model::WrenchZonotope Z(c.J, c.bounds.tau_min, c.bounds.tau_max);
    const Vec3 w = Vec3(n01(rng), n01(rng), 0.1 * n01(rng)).normalized();
    const double t = boundary_distance(Z, w);
    for (double rel : {1e-3, 1e-6}) {
      CableVector tau;
      const Wrench inside = Z.centre() + (1.0 - rel) * t * w;
      ASSERT_EQ(solver.solve(c.J, inside, c.bounds, tau).status, ForceStatus::kOk)
          << "rel " << rel << " inside\n"
          << describe(c);
      const std::string why = kkt_violation(c.J, inside, c.bounds, tau, 1e-7);
      ASSERT_TRUE(why.empty()) << why << "\n" << describe(c);
      const Wrench outside = Z.centre() + (1.0 + rel) * t * w;
      ASSERT_EQ(solver.solve(c.J, outside, c.bounds, tau).status, ForceStatus::kInfeasible)
          << "rel " << rel << " outside\n"
          << describe(c);
    }
    CableVector tau;
    const Wrench on = Z.centre() + t * w;
    if (solver.solve(c.J, on, c.bounds, tau).status == ForceStatus::kOk) {
      EXPECT_TRUE(((tau - c.bounds.tau_min).array() >= 0).all());
      EXPECT_TRUE(((c.bounds.tau_max - tau).array() >= 0).all());
      EXPECT_LT((c.J.transpose() * tau + on).norm(), 1e-5) << describe(c);
    }
  }
}

TEST(ForceDistribution, InvalidInputLeavesForcesUntouched) {
  const ForceDistributor dist(test::shipped_config().controller.forces, exact_params());
  CableVector q;
  Jacobian J;
  ASSERT_EQ(test::shipped_robot().inverse_kinematics(Pose::Zero(), q, &J), model::PoseStatus::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Wrench& f : {Wrench(nan, 0, 0), Wrench(0, inf, 0), Wrench(0, 0, -inf)}) {
    CableVector tau = CableVector::Constant(42.0);
    EXPECT_EQ(dist.solve(J, f, tau).status, ForceStatus::kInvalidInput);
    EXPECT_EQ(dist.closed_form(J, f, tau).status, ForceStatus::kInvalidInput);
    EXPECT_EQ(dist.exact(J, f, tau).status, ForceStatus::kInvalidInput);
    EXPECT_EQ(tau, CableVector::Constant(42.0));
  }
  Jacobian bad = J;
  bad(2, 1) = nan;
  CableVector tau = CableVector::Constant(42.0);
  EXPECT_EQ(dist.solve(bad, Wrench(0, 70, 0), tau).status, ForceStatus::kInvalidInput);
  // Rank-deficient J_ik (all cables along one line): no unique pseudoinverse, Eq. 3.5.
  Jacobian flat = Jacobian::Zero();
  flat.col(0).setOnes();
  EXPECT_EQ(dist.solve(flat, Wrench(10, 0, 0), tau).status, ForceStatus::kInvalidInput);
  EXPECT_EQ(tau, CableVector::Constant(42.0));
  // Invalid bounds are rejected at construction.
  CableForceBounds b = CableForceBounds::uniform(10, 280, 50);
  b.tau_min[3] = 300;
  EXPECT_THROW(ForceDistributor(b, exact_params()), std::invalid_argument);
}

TEST(ForceDistribution, InfeasibleWrenchIsReportedAndForcesHeld) {
  const ForceDistributor dist(test::shipped_config().controller.forces, exact_params());
  CableVector q;
  Jacobian J;
  ASSERT_EQ(test::shipped_robot().inverse_kinematics(Pose::Zero(), q, &J), model::PoseStatus::kOk);
  // 6 cables × 280 N cannot push 2000 N sideways.
  CableVector tau = CableVector::Constant(7.0);
  const ForceResult r = dist.solve(J, Wrench(2000, 0, 0), tau);
  EXPECT_EQ(r.status, ForceStatus::kInfeasible);
  EXPECT_EQ(r.method, ForceMethod::kNone);
  EXPECT_EQ(tau, CableVector::Constant(7.0));
}

TEST(ForceDistribution, PerCableLimitsAreRespected) {
  std::mt19937 rng(5);
  const ExactForceSolver solver(exact_params());
  int solved = 0;
  for (int k = 0; k < 1000; ++k) {
    const ForceCase c = test::random_force_case(rng, 250.0, 30.0, true);
    CableVector t;
    if (solver.solve(c.J, c.f_d, c.bounds, t).status == ForceStatus::kOk) {
      ++solved;
      ASSERT_TRUE(kkt_violation(c.J, c.f_d, c.bounds, t, 1e-7).empty()) << describe(c);
    }
    CableVector tc;
    if (closed_form_distribution(c.J, c.f_d, c.bounds, 1e-9, tc).status == ForceStatus::kOk) {
      ASSERT_TRUE(((tc - c.bounds.tau_min).array() >= 0).all()) << describe(c);
      ASSERT_TRUE(((c.bounds.tau_max - tc).array() >= 0).all()) << describe(c);
    }
  }
  EXPECT_GT(solved, 250);
}

TEST(ForceDistribution, SolversAllocateNothing) {
  std::mt19937 rng(3);
  std::vector<ForceCase> cases;
  for (int k = 0; k < 200; ++k) cases.push_back(test::random_force_case(rng));
  const ForceDistributor dist(test::shipped_config().controller.forces, exact_params());
  CableVector tau = CableVector::Zero();
  int sink = 0;
  test::AllocationScope scope;
  for (const ForceCase& c : cases) {
    sink += static_cast<int>(dist.solve(c.J, c.f_d, tau).status);
    sink += static_cast<int>(dist.closed_form(c.J, c.f_d, tau).status);
    sink += static_cast<int>(dist.exact(c.J, c.f_d, tau).status);
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GE(sink, 0);
}

}  // namespace
}  // namespace dartcatch::control
