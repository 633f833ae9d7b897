// Re-run of a logged throw (issue 8 "Replay and inspection"): what the replay window's Re-run
// costs — replay::replay_tracking on the logged frames (BM_rerun_tracking) and
// replay::rerun_motion, two runs of the control stage and the elastic plant over the logged cycles
// (BM_rerun_motion). The log: one T20 throw of the lockstep catch loop (seed 7, ≈ 2.1 s,
// 16,700 cycles, 750 frames), recorded once into a temporary folder.

#include <benchmark/benchmark.h>

#include "config/config.hpp"
#include "io/log/throw_log.hpp"
#include "runtime/replay/motion_replay.hpp"
#include "runtime/replay/tracking_replay.hpp"
#include "support/recorded_throw.hpp"

namespace dartcatch {
namespace {

const io::ThrowLog& logged_throw() {
  static const io::ThrowLog log = test::record_catch_loop_throw({model::Ring::kTriple, 20}, 7);
  return log;
}

void BM_rerun_tracking(benchmark::State& state) {
  const io::ThrowLog& log = logged_throw();
  const config::Config config = config::load_config_from_texts(log.config);
  for (auto _ : state) {
    const replay::ReplayResult r =
        replay::replay_tracking(log, config, config.recorder.replay_lead_time);
    benchmark::DoNotOptimize(r.identical);
  }
  state.counters["frames"] = static_cast<double>(log.frames.size());
}
BENCHMARK(BM_rerun_tracking)->Unit(benchmark::kMillisecond);

void BM_rerun_motion(benchmark::State& state) {
  const io::ThrowLog& log = logged_throw();
  const config::Config config = config::load_config_from_texts(log.config);
  const replay::ReplayResult replay =
      replay::replay_tracking(log, config, config.recorder.replay_lead_time);
  double error = 0.0;
  for (auto _ : state) {
    const replay::MotionReplayResult r = replay::rerun_motion(log, config, replay);
    error = r.original_max_position_error;
    benchmark::DoNotOptimize(r.rerun.impact.miss_distance);
  }
  state.counters["cycles"] = static_cast<double>(log.cycles.size());
  state.counters["recorded_pose_error_m"] = error;
}
BENCHMARK(BM_rerun_motion)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dartcatch
