// Flight prediction (issue 4): one impact prediction (Heun, N_p = 80, Eq. 6.44) from states of
// a PARAMETERS.md throw, the dart model's derivative and Jacobian (used by the EKF every frame),
// and one rotation plan (Eq. 6.49–6.50).

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "bench/bench_util.hpp"
#include "config/config.hpp"
#include "model/dart_model.hpp"
#include "tracking/impact_predictor.hpp"
#include "tracking/rotation_planner.hpp"

namespace dartcatch {
namespace {

using model::DartState;

const config::Config& config() {
  static const config::Config c = config::load_config();
  return c;
}

/// Airborne states spread over throws of PARAMETERS.md (5–6.5 m/s, 15–25° up, ±6° angle of
/// attack, pitch rate −5 ± 5 rad/s), taken between release and 0.6 m before the board.
std::vector<DartState> states(std::size_t n) {
  std::mt19937 rng(17);
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const double deg = std::numbers::pi / 180.0;
  std::vector<DartState> out;
  while (out.size() < n) {
    const double v = u(5.0, 6.5), el = u(15.0, 25.0) * deg;
    DartState z;
    z << u(-0.1, 0.1), u(-0.1, 0.1), u(0.6, 2.1), 0.0, v * std::sin(el), -v * std::cos(el),
        el + u(-6, 6) * deg, u(-6, 6) * deg, u(-10.0, 0.0), u(-3.0, 3.0);
    out.push_back(z);
  }
  return out;
}

void BM_impact_prediction(benchmark::State& state) {
  const tracking::ImpactPredictor predictor(config().dart, config().board, config().impact);
  const std::vector<DartState> zs = states(1024);
  tracking::ImpactOutput out;
  tracking::ImpactInput in;
  in.switch_position = Vec3(0.0, 0.0, 3.0);
  std::size_t k = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    in.current_state = zs[k++ & 1023u];
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(predictor.predict(in, out));
    tail.add(t0);
    benchmark::DoNotOptimize(out);
  }
  tail.report(state);
}
BENCHMARK(BM_impact_prediction);

void BM_dart_derivative_jacobian(benchmark::State& state) {
  const model::DartModel m(config().dart);
  const std::vector<DartState> zs = states(1024);
  std::size_t k = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(m.derivative_jacobian(zs[k++ & 1023u], model::FlightStage::kAirborne));
    tail.add(t0);
  }
  tail.report(state);
}
BENCHMARK(BM_dart_derivative_jacobian);

void BM_rotation_plan(benchmark::State& state) {
  tracking::RotationPlanner planner(config().rotation, config().board, config().robot);
  const auto areas = model::all_target_areas();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  std::vector<tracking::PlanInput> ins;
  for (std::size_t i = 0; i < 1024; ++i) ins.push_back({Vec2(u(rng), u(rng)), areas[i % 82]});
  tracking::PlanOutput out;
  std::size_t k = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(planner.plan(ins[k++ & 1023u], out));
    tail.add(t0);
  }
  tail.report(state);
}
BENCHMARK(BM_rotation_plan);

}  // namespace
}  // namespace dartcatch
