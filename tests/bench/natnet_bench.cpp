// NatNet decoding cost per frame (docs/benchmarks.md "NatNet"). Frames as the dart tracker
// sees them: 3 dart markers plus ghosts, 3.0 and 4.1 layouts; and the real Motive capture.

#include <benchmark/benchmark.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include "bench/bench_util.hpp"
#include "io/natnet/codec.hpp"

namespace {

using namespace dartcatch::io::natnet;

std::vector<std::uint8_t> frame_bytes(Version v, int markers) {
  auto f = std::make_unique<Frame>();
  f->frame_number = 1234;
  f->labeled_count = markers;
  for (int i = 0; i < markers; ++i) {
    Marker& m = f->labeled_markers[static_cast<std::size_t>(i)];
    m.id = 50000 + i;
    m.position = {0.01f * static_cast<float>(i), 1.5f, 2.0f};
    m.size = 0.014f;
    m.params = kMarkerPointCloudSolved | kMarkerUnlabeled;
    m.residual = 0.0002f;
  }
  f->suffix.mid_exposure_ticks = 1000;
  f->suffix.data_received_ticks = 1100;
  f->suffix.transmit_ticks = 1200;
  std::vector<std::uint8_t> out(kMaxDatagram);
  out.resize(encode_frame(*f, v, out));
  return out;
}

void run(benchmark::State& state, const std::vector<std::uint8_t>& bytes, Version v) {
  auto f = std::make_unique<Frame>();
  dartcatch::bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = dartcatch::bench::now();
    const DecodeStatus s = decode_frame(bytes, v, *f);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(f->labeled_markers[0].position[0]);
    tail.add(t0);
  }
  if (decode_frame(bytes, v, *f) != DecodeStatus::kOk) state.SkipWithError("frame did not decode");
  state.counters["bytes"] = static_cast<double>(bytes.size());
  tail.report(state);
}

/// Arg: number of labeled markers (3 dart markers + ghosts).
void BM_natnet_decode_frame(benchmark::State& state) {
  const Version v{static_cast<std::uint8_t>(state.range(0)),
                  static_cast<std::uint8_t>(state.range(1)), 0, 0};
  run(state, frame_bytes(v, static_cast<int>(state.range(2))), v);
}
BENCHMARK(BM_natnet_decode_frame)
    ->ArgNames({"major", "minor", "markers"})
    ->Args({3, 0, 6})
    ->Args({4, 1, 6})
    ->Args({4, 1, 32})
    ->Args({4, 1, 256});

void BM_natnet_decode_frame_motive_capture(benchmark::State& state) {
  const auto path = std::filesystem::path(DARTCATCH_SOURCE_DIR) /
                    "tests/fuzz/corpus/natnet/motive_mocapframe_packet_v3.bin";
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                        std::istreambuf_iterator<char>()};
  run(state, bytes, {3, 0, 0, 0});
}
BENCHMARK(BM_natnet_decode_frame_motive_capture);

void BM_natnet_encode_frame(benchmark::State& state) {
  auto f = std::make_unique<Frame>();
  const auto bytes = frame_bytes({4, 1, 0, 0}, 6);
  (void)decode_frame(bytes, {4, 1, 0, 0}, *f);
  std::vector<std::uint8_t> out(kMaxDatagram);
  dartcatch::bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = dartcatch::bench::now();
    benchmark::DoNotOptimize(encode_frame(*f, {4, 1, 0, 0}, out));
    tail.add(t0);
  }
  tail.report(state);
}
BENCHMARK(BM_natnet_encode_frame);

}  // namespace
