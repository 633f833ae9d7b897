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
#include "runtime/motion_chain.hpp"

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

// A catch's late corrections (shaper.yaml correction_lead, runtime/motion_chain.hpp): a frozen
// cycle steps the generator, the correction generator and the shaper; against the plain chain's
// cycle (generator and shaper), both with the targets of BM_otg_step (the frozen chain's move
// goes to the first, the correction follows the others).
void run_chain(benchmark::State& state, bool frozen) {
  static const config::Config config = config::load_config();
  runtime::MotionChain chain(config);
  chain.rest_at(Pose::Zero());
  const auto t = targets();
  if (frozen) chain.freeze_shaped_move(t[0]);  // then every change goes unshaped
  std::size_t k = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const Pose& target = t[(k++ / 1000) & 255];
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(chain.plan(target, false).shaped.position.data());
    tail.add(t0);
    benchmark::ClobberMemory();
  }
  tail.report(state);
}

void BM_chain_plan(benchmark::State& state) { run_chain(state, false); }
void BM_chain_plan_frozen(benchmark::State& state) { run_chain(state, true); }

BENCHMARK(BM_chain_plan);
BENCHMARK(BM_chain_plan_frozen);

}  // namespace
}  // namespace dartcatch
