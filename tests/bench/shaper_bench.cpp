// Input shaper step cost per type (docs/benchmarks.md, "Input shaping"): one InputShaper::step
// on all nine signals, with the full delay line (ZV n_d + 1 = 668, ZVD/EI 2 n_d + 1 = 1335
// samples, robust 2098) in use. Budget: ≤ 0.5 µs per step. Input: a 0.1 m move back and forth
// so that every tap sees changing data.

#include <benchmark/benchmark.h>

#include <vector>

#include "bench/bench_util.hpp"
#include "config/config.hpp"
#include "motion/input_shaper.hpp"
#include "motion/shaper_oscillator.hpp"

namespace dartcatch {
namespace {

void run(benchmark::State& state, motion::ShaperType type) {
  static const config::Config config = config::load_config();
  motion::ShaperParams p = config.shaper;
  p.type = type;
  motion::InputShaper shaper(p);
  std::vector<motion::TrajectoryPoint> input =
      motion::straight_move(0.1, 2.5, 30.0, 80, p.sample_time, 0.05);
  const std::size_t n = input.size();
  for (std::size_t i = 0; i < n; ++i) {  // and back
    motion::TrajectoryPoint back = input[i];
    back.position = input[n - 1].position - input[i].position;
    back.velocity = -input[i].velocity;
    back.acceleration = -input[i].acceleration;
    input.push_back(back);
  }
  bench::TailRecorder tail;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t0 = bench::now();
    const motion::TrajectoryPoint& y = shaper.step(input[k]);
    benchmark::DoNotOptimize(y.position.data());
    tail.add(t0);
    k = k + 1 == input.size() ? 0 : k + 1;
  }
  state.counters["delay_samples"] = shaper.delay();
  state.counters["impulses"] = static_cast<double>(shaper.design().impulses.size());
  tail.report(state);
}

void BM_shaper_step_none(benchmark::State& s) { run(s, motion::ShaperType::kNone); }
void BM_shaper_step_notch(benchmark::State& s) { run(s, motion::ShaperType::kNotch); }
void BM_shaper_step_zv(benchmark::State& s) { run(s, motion::ShaperType::kZv); }
void BM_shaper_step_zvd(benchmark::State& s) { run(s, motion::ShaperType::kZvd); }
void BM_shaper_step_ei(benchmark::State& s) { run(s, motion::ShaperType::kEi); }
void BM_shaper_step_robust(benchmark::State& s) { run(s, motion::ShaperType::kRobust); }

BENCHMARK(BM_shaper_step_none);
BENCHMARK(BM_shaper_step_notch);
BENCHMARK(BM_shaper_step_zv);
BENCHMARK(BM_shaper_step_zvd);
BENCHMARK(BM_shaper_step_ei);
BENCHMARK(BM_shaper_step_robust);

}  // namespace
}  // namespace dartcatch
