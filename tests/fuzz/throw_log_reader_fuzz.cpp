// libFuzzer target over the throw-log reader (docs/log-format.md "Untrusted files"; issue 14,
// item 7). One input = the bytes of one HDF5 file, opened in memory (HDF5's core driver with a
// file image, io::read_throw_log_image) and read as a throw log. The only allowed outcomes are
// a ThrowLog within the reader's limits or an io::LogError naming the file; any other exception,
// a crash, an ASan/UBSan report, a hang (-timeout) or an allocation beyond -rss_limit_mb is a
// finding. HDF5 itself is not instrumented: coverage guides through the reader only, the
// checksums of the v2 metadata and of every chunk keep most mutations out of HDF5's parsers.
//
//   cmake -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
//         -DDARTCATCH_BUILD_FUZZERS=ON -DDARTCATCH_BUILD_TESTS=OFF \
//         -DDARTCATCH_BUILD_BENCHMARKS=OFF -DDARTCATCH_BUILD_APPS=OFF
//   ninja -C build/fuzz throw_log_reader_fuzz
//   ASAN_OPTIONS=detect_leaks=0 build/fuzz/tests/fuzz/throw_log_reader_fuzz -max_total_time=180 \
//       -rss_limit_mb=2048 -timeout=10 -max_len=262144 NEW_CORPUS_DIR tests/fuzz/corpus/throw_log
//
// detect_leaks=0: libhdf5 1.10.8 leaks on some of its error paths (LeakSanitizer: direct leaks
// from malloc inside libhdf5_serial, ~40 bytes per refused input; no handle of the reader is
// left open). First runs (2026-12-19, 2 shared cores): a SIGSEGV in H5_checksum_fletcher32
// within 408 executions (a chunk of 1 stored byte; fixed: the reader checks every chunk's stored
// size, regression_fletcher32_short_chunk.h5), then 180 s / 5910 executions, 487 edges, no
// crash.
//
// The seed corpus (tests/fuzz/corpus/throw_log: small valid logs and crafted ones) is replayed
// in CI by ThrowLogCorpus.* in tests/engine/io/log_corpus_test.cpp.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

#include "io/log/throw_log.hpp"

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dartcatch::io;
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    const ThrowLog log = read_throw_log_image(bytes, "fuzz.h5");
    // Accepted: what was allocated is within the limits and backed by the input.
    const std::uint64_t samples = log.cycles.size() * sizeof(CycleSample) +
                                  log.frames.size() * sizeof(FrameSample) +
                                  log.events.size() * sizeof(EventSample);
    check(samples <= kMaxLogSampleBytes);
    check(log.config.size() <= kMaxLogConfigFiles);
    for (const auto& [name, text] : log.config) check(text.size() <= kMaxLogConfigText);
    check(log.schema_version == kLogSchemaVersion);
    for (const EventSample& e : log.events) check(e.text[e.text.size() - 1] == '\0');
  } catch (const LogError& e) {
    check(std::string_view(e.what()).rfind("fuzz.h5: ", 0) == 0);
  }
  return 0;
}
