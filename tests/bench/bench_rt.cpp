// Cost of the real-time primitives on the control cycle's path (engine/runtime/rt/,
// docs/benchmarks.md "Real-time executor"). Single-threaded: the uncontended cost; the latency
// harness `dartcatch-cli rt-latency` measures the executor under real scheduling.

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <memory>

#include "runtime/rt/latency_histogram.hpp"
#include "runtime/rt/mailbox.hpp"
#include "runtime/rt/periodic_clock.hpp"
#include "runtime/rt/spsc_ring.hpp"

namespace dartcatch::runtime {
namespace {

struct Setpoint {  // a set-point sized like the tracking → control message: 9 doubles + stamp
  std::array<double, 9> x{};
  std::int64_t stamp = 0;
};

void BM_rt_monotonic_ns(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(monotonic_ns());
}
BENCHMARK(BM_rt_monotonic_ns);

void BM_rt_mailbox_write(benchmark::State& state) {
  auto box = std::make_unique<Mailbox<Setpoint>>();
  Setpoint s;
  for (auto _ : state) {
    ++s.stamp;
    box->write(s);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_rt_mailbox_write);

void BM_rt_mailbox_write_fetch(benchmark::State& state) {
  auto box = std::make_unique<Mailbox<Setpoint>>();
  Setpoint s;
  for (auto _ : state) {
    ++s.stamp;
    box->write(s);
    benchmark::DoNotOptimize(box->fetch());
    benchmark::DoNotOptimize(box->value().stamp);
  }
}
BENCHMARK(BM_rt_mailbox_write_fetch);

void BM_rt_mailbox_fetch_nothing_new(benchmark::State& state) {
  auto box = std::make_unique<Mailbox<Setpoint>>();
  for (auto _ : state) benchmark::DoNotOptimize(box->fetch());
}
BENCHMARK(BM_rt_mailbox_fetch_nothing_new);

void BM_rt_ring_push_pop(benchmark::State& state) {
  auto ring = std::make_unique<SpscRing<Setpoint, 1024>>();
  Setpoint s, out;
  for (auto _ : state) {
    ++s.stamp;
    benchmark::DoNotOptimize(ring->push(s));
    benchmark::DoNotOptimize(ring->pop(out));
  }
}
BENCHMARK(BM_rt_ring_push_pop);

void BM_rt_histogram_record(benchmark::State& state) {
  auto h = std::make_unique<LatencyHistogram>();
  std::int64_t v = 12'345;
  for (auto _ : state) {
    h->record(v);
    v = (v * 1103515245 + 12345) & 0xFFFFF;  // spread over the bins
  }
}
BENCHMARK(BM_rt_histogram_record);

void BM_rt_cycle_timer_complete(benchmark::State& state) {
  CycleTimer t(125'000, OverrunPolicy::kSkip);
  t.start(0);
  for (auto _ : state) benchmark::DoNotOptimize(t.complete(t.deadline_ns() + 2'000));
}
BENCHMARK(BM_rt_cycle_timer_complete);

}  // namespace
}  // namespace dartcatch::runtime
