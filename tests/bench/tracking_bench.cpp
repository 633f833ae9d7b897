// Tracking pipeline (issue 4): one camera frame of an airborne dart through marker assignment,
// EKF, throw detection, impact prediction (80 Heun steps) and rotation planning. Goal ≤ 30 µs mean.
// Frames come from seeded synthetic throws (camera.yaml noise: missing markers, 0–3 ghosts).

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench/bench_util.hpp"
#include "config/config.hpp"
#include "sim/synthetic_throw.hpp"
#include "tracking/board_pose.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch {
namespace {

using namespace tracking;
using sim::SyntheticThrow;
using sim::ThrowGenerator;

const model::TargetArea kT20{model::Ring::kTriple, 20};

struct Throws {
  config::Config c = config::load_config();
  model::DartModel model{c.dart};
  std::vector<SyntheticThrow> throws;
  Throws() {
    const ThrowGenerator gen(model, c.camera, c.thrower, c.board.surface_z);
    for (std::uint64_t s = 0; s < 16; ++s) throws.push_back(gen.generate(5000 + s));
  }
};

const Throws& data() {
  static const Throws t;
  return t;
}

/// Feeds `th` up to (not including) the first airborne frame; returns its index.
std::size_t warm_up(Tracker& tr, const SyntheticThrow& th) {
  tr.reset();
  TrackerOutput out;
  for (std::size_t k = 0; k < th.frames.size(); ++k) {
    (void)tr.step(th.frames[k], kT20, out);
    if (out.has(kEventThrowDetected)) return k + 1;
  }
  return th.frames.size();
}

void BM_tracking_frame(benchmark::State& state) {
  const Throws& d = data();
  Tracker tr(d.c.observer, d.c.dart, d.c.board, d.c.robot, d.c.impact, d.c.rotation);
  TrackerOutput out;
  std::size_t t = 0;
  std::size_t k = warm_up(tr, d.throws[0]);
  bench::TailRecorder tail;
  std::int64_t valid = 0;
  for (auto _ : state) {
    const SyntheticThrow* th = &d.throws[t];
    if (k >= th->frames.size() || th->frames[k].capture_time() > th->impact_time) {
      state.PauseTiming();
      t = (t + 1) % d.throws.size();
      th = &d.throws[t];
      k = warm_up(tr, *th);
      state.ResumeTiming();
    }
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(tr.step(th->frames[k], kT20, out));
    tail.add(t0);
    valid += out.impact_valid ? 1 : 0;
    ++k;
  }
  tail.report(state);
  state.counters["valid_fraction"] =
      static_cast<double>(valid) /
      static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
}
BENCHMARK(BM_tracking_frame);

/// A hand-held frame (assignment + EKF + acquisition of other darts), for comparison.
void BM_tracking_frame_handheld(benchmark::State& state) {
  const Throws& d = data();
  Tracker tr(d.c.observer, d.c.dart, d.c.board, d.c.robot, d.c.impact, d.c.rotation);
  TrackerOutput out;
  const SyntheticThrow& th = d.throws[0];
  // The first 100 frames are hand-held (aiming lasts ≥ 0.5 s); replay them in order, with the
  // capture times shifted forward on every pass so that time never runs backwards.
  std::vector<CameraFrame> frames(th.frames.begin(), th.frames.begin() + 100);
  const std::int64_t period =
      frames.back().capture_time_ns - frames.front().capture_time_ns + 2777778;
  std::size_t k = 0;
  bench::TailRecorder tail;
  for (auto _ : state) {
    CameraFrame& f = frames[k % frames.size()];
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(tr.step(f, kT20, out));
    tail.add(t0);
    if (++k % frames.size() == 0) {
      for (CameraFrame& g : frames) g.capture_time_ns += period;
    }
  }
  tail.report(state);
}
BENCHMARK(BM_tracking_frame_handheld);

/// The board seen by the cameras (board_pose.hpp): matching the five board.yaml markers in a
/// frame with the board's markers (0.2–0.5 mm noise), a dart's three and three ghosts, then the
/// Kabsch fit and the outlier check — the part of every Tracker::step that comes first.
void BM_board_pose_fit(benchmark::State& state) {
  const Throws& d = data();
  BoardPoseEstimator est(d.c.observer.board, d.c.board);
  CameraFrame f = d.throws[0].frames[200];
  for (int i = 0; i < d.c.board.marker_count; ++i) {
    const Vec2& b = d.c.board.markers[static_cast<std::size_t>(i)];
    RawMarker m;
    m.position = Vec3(b.x() + 2e-4 * (i % 3 - 1), b.y() - 3e-4 * (i % 2), d.c.board.surface_z);
    f.add(m);
  }
  const Pose prior = Pose::Zero();
  bench::TailRecorder tail;
  for (auto _ : state) {
    f.capture_time_ns += 2777778;
    const auto t0 = bench::now();
    benchmark::DoNotOptimize(est.step(f, prior).planar);
    tail.add(t0);
  }
  tail.report(state);
}
BENCHMARK(BM_board_pose_fit);

}  // namespace
}  // namespace dartcatch
