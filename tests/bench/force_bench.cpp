// Cable force distribution (thesis Sect. 3.1): closed form (Algorithm 3.1), exact solver, combined
// distributor. Targets (issue 2): closed form ≤ 1 µs, exact ≤ 10 µs worst case.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "bench/bench_util.hpp"
#include "control/force_distribution.hpp"
#include "support/force_cases.hpp"

namespace {

using namespace dartcatch;
using test::ForceCase;

const control::ExactSolverParams& exact_params() {
  return test::shipped_config().force_distribution.exact;
}

// The controller's inputs: poses in the workspace, f_d = g + m_EE·a (‖a‖ ≤ 30 m/s²), |M_z| ≤ 30.
const std::vector<ForceCase>& typical_cases() {
  static const std::vector<ForceCase> v = [] {
    std::mt19937 rng(1);
    const double m = test::shipped_config().robot.ee_mass;
    std::vector<ForceCase> out;
    for (int k = 0; k < 4096; ++k) {
      ForceCase c = test::random_force_case(rng, m * 30.0, 30.0);
      c.bounds = control::CableForceBounds::uniform(test::shipped_config().controller.forces);
      out.push_back(c);
    }
    return out;
  }();
  return v;
}

// The hardest feasible cases found in 200,000 random draws: the closed form fails or returns a
// sub-optimal τ, or the exact solver needs the most active-set steps.
const std::vector<ForceCase>& hard_cases() {
  static const std::vector<ForceCase> v = [] {
    std::mt19937 rng(2);
    const control::ExactForceSolver solver(exact_params());
    std::vector<std::pair<int, ForceCase>> scored;
    for (int k = 0; k < 200000; ++k) {
      const ForceCase c = test::random_force_case(rng, 650.0, 60.0);
      CableVector t;
      control::ExactInfo info;
      if (solver.solve(c.J, c.f_d, c.bounds, t, &info).status != control::ForceStatus::kOk)
        continue;
      const control::ForceResult cf =
          control::closed_form_distribution(c.J, c.f_d, c.bounds, exact_params().tolerance, t);
      const bool cf_bad = cf.status != control::ForceStatus::kOk || !cf.optimal;
      scored.emplace_back(info.active_set_steps + (cf_bad ? 100 : 0), c);
    }
    std::sort(scored.begin(), scored.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<ForceCase> out;
    for (std::size_t i = 0; i < std::min<std::size_t>(1024, scored.size()); ++i) {
      out.push_back(scored[i].second);
    }
    return out;
  }();
  return v;
}

template <class F>
void run(benchmark::State& state, const std::vector<ForceCase>& cases, F&& solve) {
  bench::TailRecorder tail;
  CableVector tau = CableVector::Zero();
  std::size_t i = 0;
  for (auto _ : state) {
    const ForceCase& c = cases[i++ % cases.size()];
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(solve(c, tau));
    tail.add(t0);
    benchmark::DoNotOptimize(tau);
  }
  tail.report(state);
}

void BM_force_distribution_closed_form(benchmark::State& state) {
  const double tol = exact_params().tolerance;
  run(state, typical_cases(), [&](const ForceCase& c, CableVector& tau) {
    return control::closed_form_distribution(c.J, c.f_d, c.bounds, tol, tau).status;
  });
}
BENCHMARK(BM_force_distribution_closed_form);

void BM_force_distribution_closed_form_hard(benchmark::State& state) {
  const double tol = exact_params().tolerance;
  run(state, hard_cases(), [&](const ForceCase& c, CableVector& tau) {
    return control::closed_form_distribution(c.J, c.f_d, c.bounds, tol, tau).status;
  });
}
BENCHMARK(BM_force_distribution_closed_form_hard);

void BM_force_distribution_exact_typical(benchmark::State& state) {
  const control::ExactForceSolver solver(exact_params());
  run(state, typical_cases(), [&](const ForceCase& c, CableVector& tau) {
    return solver.solve(c.J, c.f_d, c.bounds, tau).status;
  });
}
BENCHMARK(BM_force_distribution_exact_typical);

void BM_force_distribution_exact(benchmark::State& state) {  // the hardest cases found
  const control::ExactForceSolver solver(exact_params());
  run(state, hard_cases(), [&](const ForceCase& c, CableVector& tau) {
    return solver.solve(c.J, c.f_d, c.bounds, tau).status;
  });
}
BENCHMARK(BM_force_distribution_exact);

// Worst-case bound: the enumeration fallback alone (the active-set phase stopped after 1 step).
void BM_force_distribution_exact_enumeration(benchmark::State& state) {
  control::ExactSolverParams p = exact_params();
  p.max_iterations = 1;
  const control::ExactForceSolver solver(p);
  run(state, hard_cases(), [&](const ForceCase& c, CableVector& tau) {
    return solver.solve(c.J, c.f_d, c.bounds, tau).status;
  });
}
BENCHMARK(BM_force_distribution_exact_enumeration);

void BM_force_distribution_distributor_typical(benchmark::State& state) {
  const control::ForceDistributor dist(test::shipped_config().controller.forces, exact_params());
  run(state, typical_cases(),
      [&](const ForceCase& c, CableVector& tau) { return dist.solve(c.J, c.f_d, tau).status; });
}
BENCHMARK(BM_force_distribution_distributor_typical);

void BM_force_distribution_distributor_hard(benchmark::State& state) {
  run(state, hard_cases(), [&](const ForceCase& c, CableVector& tau) {
    const control::ForceDistributor dist(c.bounds, exact_params());
    return dist.solve(c.J, c.f_d, tau).status;
  });
}
BENCHMARK(BM_force_distribution_distributor_hard);

}  // namespace
