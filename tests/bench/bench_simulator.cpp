// The simulator's virtual cameras and thrower (issue 5; docs/benchmarks.md "Cameras and
// thrower"): one camera frame, one 8 kHz step of the true dart in flight, and one whole throw.

#include <benchmark/benchmark.h>

#include <array>

#include "bench/bench_util.hpp"
#include "config/config.hpp"
#include "sim/camera_system.hpp"
#include "sim/thrower.hpp"

namespace dartcatch {
namespace {

const config::Config& config() {
  static const config::Config c = config::load_config();
  return c;
}

/// One frame of three dart markers with the shipped noise model (0–3 ghosts, missing bursts).
static void BM_camera_capture(benchmark::State& state) {
  sim::CameraSystem cams(config().camera, 1);
  const std::array<Vec3, 3> dart{Vec3(0.0, 0.1, 1.5), Vec3(0.0, 0.12, 1.55), Vec3(0.0, 0.13, 1.6)};
  CameraFrame f;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = bench::now();
    cams.capture(dart, f);
    benchmark::DoNotOptimize(f.count);
    tail.add(t0);
  }
  tail.report(state);
}
BENCHMARK(BM_camera_capture);

/// advance() at the control rate (8 kHz) while the dart flies: one RK4 step of the true dart
/// (the internal grid is 8 kHz) plus the partial step to the call time. Throws are restarted
/// outside the timing when the dart has hit the board.
static void BM_thrower_advance_8khz(benchmark::State& state) {
  const config::Config& c = config();
  sim::SimulatedThrower th(c.thrower_sim, c.dart, c.board, "amateur");
  const model::TargetArea t20{model::Ring::kTriple, 20};
  std::uint64_t seed = 1;
  double t = 0.0;
  auto restart = [&] {
    th.start(seed++, 0.0, t20);
    t = th.release_time();
    th.advance(t, Pose::Zero());
  };
  restart();
  bench::TailRecorder tail;
  for (auto _ : state) {
    t += 1.0 / 8000.0;
    const auto t0 = bench::now();
    th.advance(t, Pose::Zero());
    tail.add(t0);
    if (th.phase() != sim::ThrowPhase::kAirborne) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
  }
  tail.report(state);
}
BENCHMARK(BM_thrower_advance_8khz);

/// A whole throw: start() (sampling and the aiming iteration) and the flight to the board,
/// advanced at 360 Hz (the result does not depend on the call rate).
static void BM_thrower_whole_throw(benchmark::State& state) {
  const config::Config& c = config();
  sim::SimulatedThrower th(c.thrower_sim, c.dart, c.board, "amateur");
  const model::TargetArea t20{model::Ring::kTriple, 20};
  std::uint64_t seed = 1;
  for (auto _ : state) {
    th.start(seed++, 0.0, t20);
    double t = th.release_time();
    while (th.phase() == sim::ThrowPhase::kHandHeld || th.phase() == sim::ThrowPhase::kAirborne) {
      th.advance(t += 1.0 / 360.0, Pose::Zero());
    }
    benchmark::DoNotOptimize(th.outcome().impact_board);
  }
}
BENCHMARK(BM_thrower_whole_throw)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dartcatch
