// Robot model: inverse kinematics + Jacobian, its derivative, forward kinematics (issue 2).

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "bench/bench_util.hpp"
#include "config/config.hpp"
#include "model/cable_robot.hpp"
#include "model/forward_kinematics.hpp"

namespace dartcatch {
namespace {

const model::CableRobot& robot() {
  static const model::CableRobot r(config::load_config().robot);
  return r;
}

std::vector<Pose> poses(std::size_t n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose> out;
  while (out.size() < n) {
    const Pose x(0.3 * u(rng), 0.3 * u(rng), 0.5 * u(rng));
    if (x.head<2>().norm() <= 0.3) out.push_back(x);
  }
  return out;
}

void BM_inverse_kinematics_jacobian(benchmark::State& state) {
  const auto xs = poses(1024);
  CableVector q;
  Jacobian J;
  std::size_t i = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(robot().inverse_kinematics(xs[i++ & 1023], q, &J));
    benchmark::DoNotOptimize(J.data());
    tail.add(t0);
  }
  tail.report(state);
}
BENCHMARK(BM_inverse_kinematics_jacobian);

void BM_jacobian_derivative(benchmark::State& state) {
  const auto xs = poses(1024);
  Jacobian Jd;
  std::size_t i = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(robot().jacobian_derivative(xs[i++ & 1023], Pose(1.0, -0.5, 3.0), Jd));
    benchmark::DoNotOptimize(Jd.data());
    tail.add(t0);
  }
  tail.report(state);
}
BENCHMARK(BM_jacobian_derivative);

// Warm start as in the control cycle: the previous pose is one cycle (125 µs) away at full
// speed (2.5 m/s, 12 rad/s), and the lengths carry 0.1 mm of noise.
void BM_forward_kinematics(benchmark::State& state) {
  const auto xs = poses(1024);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> noise(-1e-4, 1e-4);
  std::vector<CableVector> qs(xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) {
    (void)robot().inverse_kinematics(xs[k], qs[k]);
    for (int c = 0; c < kNumCables; ++c) qs[k][c] += noise(rng);
  }
  const Pose cycle(2.5 * 125e-6 / 1.414, 2.5 * 125e-6 / 1.414, 12 * 125e-6);
  std::size_t i = 0;
  long iterations = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    Pose x = xs[k] - cycle;
    const auto t0 = bench::now();
    const model::FkResult r = model::forward_kinematics(robot(), qs[k], x);
    tail.add(t0);
    iterations += r.iterations;
    benchmark::DoNotOptimize(x.data());
  }
  tail.report(state);
  state.counters["lm_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_forward_kinematics);

}  // namespace
}  // namespace dartcatch
