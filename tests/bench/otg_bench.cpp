// Online trajectory generator (issue 3): one step() = translation (2D) + rotation (1D) + jerk
// filter, for the shipped FIR (N = 80), the IIR (n = 3) and no filter. The set-point jumps
// between random targets every 1000 steps so that every branch of Algorithm 4.1 (acceleration,
// velocity limit, switching blend, braking, termination, rest) is in the sample.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "bench/bench_util.hpp"
#include "config/config.hpp"
#include "motion/trajectory_generator.hpp"

namespace dartcatch {
namespace {

std::vector<Pose> targets() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose> t;
  for (int i = 0; i < 256; ++i) t.emplace_back(0.25 * u(rng), 0.25 * u(rng), 0.6 * u(rng));
  return t;
}

void run(benchmark::State& state, motion::JerkFilterType type) {
  motion::MotionParams p = config::load_config().motion;
  p.filter.type = type;
  motion::TrajectoryGenerator otg(p);
  const auto t = targets();
  motion::TrajectoryPoint out;
  std::size_t k = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const Pose& target = t[(k++ / 1000) & 255];
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(otg.step(target, out));
    tail.add(t0);
    benchmark::ClobberMemory();
  }
  tail.report(state);
}

void BM_otg_step(benchmark::State& state) { run(state, motion::JerkFilterType::kFir); }
void BM_otg_step_iir(benchmark::State& state) { run(state, motion::JerkFilterType::kIir); }
void BM_otg_step_unfiltered(benchmark::State& state) { run(state, motion::JerkFilterType::kNone); }

BENCHMARK(BM_otg_step);
BENCHMARK(BM_otg_step_iir);
BENCHMARK(BM_otg_step_unfiltered);

}  // namespace
}  // namespace dartcatch
