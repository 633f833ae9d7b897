// The whole controller step (issue 2: ≤ 10 µs): forward kinematics (warm), J_ik, velocity
// estimate, PD+ wrench, force distribution, J̇_ik and winch-inertia compensation, safety checks.

#include <benchmark/benchmark.h>

#include <vector>

#include "bench/bench_util.hpp"
#include "config/config.hpp"
#include "runtime/lockstep_loop.hpp"

namespace dartcatch {
namespace {

// Records the Eq. 7.1 move in closed loop, then replays its (set-point, measurement) pairs
// through a fresh controller: realistic warm starts and force distributions at speed.
void BM_controller_step(benchmark::State& state) {
  const config::Config cfg = config::load_config();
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

namespace dartcatch {
namespace {

// One 125 µs control cycle of the lockstep simulation: generator, shaper, controller and
// plant_rate/rate plant steps. The simulator issue asks for ≥ 20× real time: ≤ 6.25 µs per cycle
// for the robot's part of the budget.
void lockstep_cycle(benchmark::State& state, sim::PlantKind kind) {
  const config::Config cfg = config::load_config();
  runtime::LockstepLoop loop(cfg, kind);
  const Pose targets[2] = {Pose(0.1, 0.0, 0.0), Pose(0.0, 0.1, 0.3)};
  int k = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(loop.step(targets[(k++ / 4000) & 1]).control.torque.data());
    tail.add(t0);
  }
  tail.report(state);
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * cfg.controller.sample_time,
                         benchmark::Counter::kIsRate);
}
void BM_lockstep_cycle_elastic(benchmark::State& state) {
  lockstep_cycle(state, sim::PlantKind::kElastic);
}
void BM_lockstep_cycle_rigid(benchmark::State& state) {
  lockstep_cycle(state, sim::PlantKind::kRigid);
}
BENCHMARK(BM_lockstep_cycle_elastic);
BENCHMARK(BM_lockstep_cycle_rigid);

}  // namespace
}  // namespace dartcatch
