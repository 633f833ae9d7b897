// The whole controller step (issue 2: ≤ 10 µs): forward kinematics (warm), J_ik, velocity
// estimate, PD+ wrench, force distribution, J̇_ik and winch-inertia compensation, safety checks.

#include <benchmark/benchmark.h>

#include <vector>

#include "bench/bench_util.hpp"
#include "io/config.hpp"
#include "runtime/lockstep_loop.hpp"

namespace dartcatch {
namespace {

// Records the Eq. 7.1 move in closed loop, then replays its (set-point, measurement) pairs
// through a fresh controller: realistic warm starts and force distributions at speed.
void BM_controller_step(benchmark::State& state) {
  const io::Config cfg = io::load_config();
  runtime::LockstepLoop loop(cfg);
  std::vector<control::ControllerSetpoint> sps;
  std::vector<control::ControllerMeasurement> ms;
  for (int k = 0; k < 2400; ++k) {
    ms.push_back({loop.plant().motor_angle(), loop.plant().motor_velocity()});
    const runtime::CycleRecord& r = loop.step(Pose(0.2, 0.2, 0.0));
    sps.push_back(r.control.setpoint);
  }
  control::Controller controller(cfg.robot, cfg.controller, cfg.force_distribution.exact);
  control::ControllerOutput out;
  std::size_t k = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    if (k == sps.size()) {
      state.PauseTiming();
      controller.calibrate(Pose::Zero(), CableVector::Zero());
      k = 0;
      state.ResumeTiming();
    }
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(controller.step(sps[k], ms[k], out));
    tail.add(t0);
    ++k;
  }
  tail.report(state);
}
BENCHMARK(BM_controller_step);

}  // namespace
}  // namespace dartcatch
