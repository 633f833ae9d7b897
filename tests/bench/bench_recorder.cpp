// Flight recorder (docs/log-format.md): the real-time cost of one push, and the logger's write
// throughput for one throw of 2 s at 8 kHz (16,000 cycles + the camera frames of a synthetic
// throw + events) from begin_throw to the renamed file.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "bench/bench_util.hpp"
#include "engine/io/log_test_util.hpp"
#include "io/log/throw_log.hpp"

namespace dartcatch {
namespace {

namespace fs = std::filesystem;

// The control thread's cost of pushing one CycleSample (~450 bytes) into the ring, with the
// logger draining concurrently. The folder is unusable on purpose, so the logger drains and
// discards (the push path is the same; no gigabytes of files).
void BM_recorder_push_cycle(benchmark::State& state) {
  test_log::TempDir dir("bench_push");
  { std::ofstream(dir.path / "file") << "x"; }
  io::RecorderParams p = test_log::recorder_params(dir.path / "file" / "logs");
  io::FlightRecorder rec(p, {});
  io::ThrowHeader h;
  (void)rec.begin_throw(h);
  std::mt19937_64 rng(1);
  const io::CycleSample s = test_log::synthetic_cycle(1, 1.0 / 8000, rng);
  bench::TailRecorder tail;
  std::int64_t dropped = 0;
  for (auto _ : state) {
    const auto t0 = bench::now();
    dropped += rec.push(s) == io::PushStatus::kDropped ? 1 : 0;
    tail.add(t0);
  }
  (void)rec.end_throw({});
  tail.report(state);
  state.counters["dropped"] = static_cast<double>(dropped);
  state.counters["sample_bytes"] = sizeof(io::CycleSample);
}
BENCHMARK(BM_recorder_push_cycle);

// One 2 s throw from begin_throw to the closed, fsync'd, renamed file; argument: deflate level.
void BM_recorder_write_throw(benchmark::State& state) {
  test_log::TempDir dir("bench_write");
  io::ThrowLog log = test_log::make_log(3, 16000);
  io::RecorderParams p = test_log::recorder_params(dir.path);
  p.compression = static_cast<int>(state.range(0));
  p.fsync = true;
  const std::size_t bytes = log.cycles.size() * sizeof(io::CycleSample) +
                            log.frames.size() * sizeof(io::FrameSample) +
                            log.events.size() * sizeof(io::EventSample);
  io::FlightRecorder rec(p, {test_log::shipped().texts, ""});
  std::uint32_t index = 0;
  double file_bytes = 0;
  for (auto _ : state) {
    log.header.index = ++index;
    (void)test_log::record(rec, log);
    if (!rec.wait_idle(60)) state.SkipWithError("logger did not finish");
    state.PauseTiming();
    char name[32];
    std::snprintf(name, sizeof name, "throw_%04u.h5", index);
    file_bytes = static_cast<double>(fs::file_size(dir.path / name));
    fs::remove(dir.path / name);
    state.ResumeTiming();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes));
  state.counters["sample_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["file_MB"] = file_bytes / 1e6;
  state.counters["frames"] = static_cast<double>(log.frames.size());
  if (rec.health().state != io::RecorderState::kOk) state.SkipWithError("recorder failed");
}
BENCHMARK(BM_recorder_write_throw)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace dartcatch
