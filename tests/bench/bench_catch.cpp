// The closed catch loop in lockstep at full fidelity (issue 5 "Speed", issue 6): 32 kHz elastic
// plant, six CiA 402 drives, 360 Hz virtual cameras, tracking, state machine, OTG, shaper,
// PD+ controller. BM_catch_throw runs whole throws (≈ 2 s of simulated time each); the counter
// realtime_factor is simulated seconds per CPU second on one core (≥ 20 required).
// BM_catch_cycle is one control cycle of that loop during a throw.

#include <benchmark/benchmark.h>

#include "bench/bench_util.hpp"
#include "common/clock.hpp"
#include "config/config.hpp"
#include "runtime/catch_loop.hpp"
#include "runtime/drive_master.hpp"

namespace dartcatch {
namespace {

void BM_catch_throw(benchmark::State& state) {
  const config::Config cfg = config::load_config();
  const model::TargetArea t20{model::Ring::kTriple, 20};
  double simulated = 0.0, cpu = 0.0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    runtime::CatchLoop loop(cfg, {});
    const double c0 = thread_cpu_seconds();
    const runtime::ThrowReport r = loop.run_throw(t20, seed++);
    cpu += thread_cpu_seconds() - c0;
    simulated += loop.time();
    benchmark::DoNotOptimize(r.hit);
  }
  state.counters["simulated_s_per_throw"] = simulated / static_cast<double>(state.iterations());
  state.counters["realtime_factor"] = simulated / cpu;
}
BENCHMARK(BM_catch_throw)->Unit(benchmark::kMillisecond)->Iterations(20);

void BM_catch_cycle(benchmark::State& state) {
  const config::Config cfg = config::load_config();
  const model::TargetArea t20{model::Ring::kTriple, 20};
  runtime::CatchLoop loop(cfg, {});
  bench::TailRecorder tail;
  std::uint64_t seed = 1;
  auto restart = [&] {
    loop.reset_ready(seed);
    (void)loop.command(runtime::OperatorCommand::kArm, t20);
    loop.world().start_throw(seed++, loop.time() + 0.02, t20);
  };
  restart();
  double end = loop.time() + 2.0;
  for (auto _ : state) {
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(loop.step());
    tail.add(t0);
    if (loop.time() > end) {
      state.PauseTiming();
      restart();
      end = loop.time() + 2.0;
      state.ResumeTiming();
    }
  }
  tail.report(state);
}
BENCHMARK(BM_catch_cycle)->Iterations(200000);

}  // namespace
}  // namespace dartcatch

namespace dartcatch {
namespace {

/// The simulator alone at full fidelity (issue 5 "Speed"): six CiA 402 drives + elastic plant at
/// 32 kHz, the thrower's true dart, 360 Hz cameras, for one throw of ≈ 2 s; the drives hold the
/// plant's static torques (no engine in the loop). realtime_factor = simulated s per CPU s.
void BM_sim_world_throw(benchmark::State& state) {
  const config::Config cfg = config::load_config();
  const model::TargetArea t20{model::Ring::kTriple, 20};
  runtime::SimWorld world(cfg, sim::PlantKind::kElastic, "amateur", 1);
  runtime::DriveMaster master(cfg.drives.encoder_counts);
  cia402::RxArray rx{};
  double simulated = 0.0, cpu = 0.0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    world.reset(cfg.runtime.home, seed);
    const CableVector holding = -cfg.robot.winch_ratio * world.plant().cable_force();
    world.start_throw(seed++, 0.05, t20);
    const double c0 = thread_cpu_seconds();
    int frames = 0;
    while (world.time() < 2.0) {
      master.feedback(world.feedback());
      master.command(true, holding, rx);
      world.advance(rx);
      while (world.next_arrived_frame() != nullptr) ++frames;
    }
    cpu += thread_cpu_seconds() - c0;
    simulated += world.time();
    benchmark::DoNotOptimize(frames);
  }
  state.counters["realtime_factor"] = simulated / cpu;
}
BENCHMARK(BM_sim_world_throw)->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
}  // namespace dartcatch
