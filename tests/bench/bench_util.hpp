#pragma once
// Tail statistics for Google Benchmark (STYLE.md: "benchmarks report the tail").
//
//   static void BM_thing(benchmark::State& state) {
//     bench::TailRecorder tail;
//     for (auto _ : state) {
//       const auto t0 = bench::now();
//       benchmark::DoNotOptimize(step());
//       tail.add(t0);
//     }
//     tail.report(state);  // counters p50_ns, p99_ns, p999_ns, max_ns
//   }
// The per-call clock read costs ≈ 20 ns and is included in the tail counters (not in the mean
// that Google Benchmark reports, which it measures over the whole loop).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

namespace dartcatch::bench {

using Clock = std::chrono::steady_clock;
inline Clock::time_point now() { return Clock::now(); }

class TailRecorder {
 public:
  explicit TailRecorder(std::size_t capacity = 1u << 22) { samples_.reserve(capacity); }
  void add(Clock::time_point start) {
    const auto dt = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
    if (samples_.size() < samples_.capacity()) samples_.push_back(dt);
  }
  void report(benchmark::State& state) {
    if (samples_.empty()) return;
    std::sort(samples_.begin(), samples_.end());
    auto q = [&](double p) {
      return samples_[std::min(samples_.size() - 1,
                               static_cast<std::size_t>(p * static_cast<double>(samples_.size())))];
    };
    state.counters["p50_ns"] = q(0.50);
    state.counters["p99_ns"] = q(0.99);
    state.counters["p999_ns"] = q(0.999);
    state.counters["max_ns"] = samples_.back();
  }

 private:
  std::vector<double> samples_;
};

}  // namespace dartcatch::bench
