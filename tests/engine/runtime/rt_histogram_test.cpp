// Latency histogram (engine/runtime/rt/latency_histogram.hpp): bin geometry, percentiles against
// the exact order statistics of seeded samples (within one bin, ≤ 1/32 relative), and a
// concurrent writer/reader run (tsan preset).

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "rt_test_util.hpp"
#include "runtime/rt/latency_histogram.hpp"

namespace dartcatch::runtime {
namespace {

using H = HistogramSnapshot;

TEST(RtHistogram, BinsTileTheAxisWithRelativeWidthAtMostOne32nd) {
  EXPECT_EQ(H::kBins, 1024u);
  EXPECT_EQ(H::bin_lower(0), 0);
  for (std::size_t b = 0; b + 1 < H::kBins; ++b) {
    ASSERT_EQ(H::bin_upper(b) + 1, H::bin_lower(b + 1)) << "gap or overlap after bin " << b;
    ASSERT_EQ(H::bin_of(H::bin_lower(b)), b);
    ASSERT_EQ(H::bin_of(H::bin_upper(b)), b);
    const double width = static_cast<double>(H::bin_upper(b) - H::bin_lower(b) + 1);
    if (H::bin_lower(b) >= 32) {
      ASSERT_LE(width / static_cast<double>(H::bin_lower(b)), 1.0 / 32.0 + 1e-12) << b;
    }
  }
  EXPECT_EQ(H::bin_of(-5), 0u);
  EXPECT_EQ(H::bin_of(std::int64_t{1} << 40), H::kBins - 1) << "beyond 2^36 ns: the last bin";
  EXPECT_EQ(H::bin_lower(H::kBins - 1), (std::int64_t{63}) << 30);
}

RC_GTEST_PROP(RtHistogram, EveryValueLiesInItsBin, ()) {
  const auto v = *rc::gen::inRange<std::int64_t>(0, std::int64_t{1} << 36);
  const std::size_t b = H::bin_of(v);
  RC_ASSERT(H::bin_lower(b) <= v);
  RC_ASSERT(v <= H::bin_upper(b));
}

TEST(RtHistogram, EmptyAndSingleValue) {
  auto h = std::make_unique<LatencyHistogram>();
  H s = h->snapshot();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.p50(), 0);
  EXPECT_EQ(s.percentile(1.0), 0);
  EXPECT_EQ(h->max(), 0);
  h->record(12'345);
  s = h->snapshot();
  EXPECT_EQ(s.count, 1u);
  EXPECT_EQ(s.min_ns, 12'345);
  EXPECT_EQ(s.max_ns, 12'345);
  EXPECT_EQ(s.p50(), 12'345) << "clamped to [min, max]";
  EXPECT_EQ(s.p999(), 12'345);
  EXPECT_DOUBLE_EQ(s.mean(), 12'345.0);
  h->reset();
  EXPECT_EQ(h->snapshot().count, 0u);
}

// Seeded lognormal samples (wake latencies look like that: a body around tens of µs and a long
// tail): every percentile is within one bin of the exact order statistic.
TEST(RtHistogram, PercentilesMatchExactOrderStatisticsWithinOneBin) {
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937_64 rng(seed);
    std::lognormal_distribution<double> dist(std::log(50'000.0), 0.8);  // median 50 µs
    auto h = std::make_unique<LatencyHistogram>();
    std::vector<std::int64_t> values(20'000);
    for (auto& v : values) {
      v = static_cast<std::int64_t>(dist(rng));
      h->record(v);
    }
    std::sort(values.begin(), values.end());
    const H s = h->snapshot();
    ASSERT_EQ(s.count, values.size());
    EXPECT_EQ(s.max_ns, values.back());
    EXPECT_EQ(s.min_ns, values.front());
    EXPECT_EQ(s.percentile(1.0), values.back());
    for (const double p : {0.01, 0.1, 0.5, 0.9, 0.99, 0.999}) {
      const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
      const std::int64_t exact = values[rank - 1];
      const std::int64_t got = s.percentile(p);
      EXPECT_GE(got, exact) << "seed " << seed << " p " << p << ": upper bin edge";
      EXPECT_LE(static_cast<double>(got - exact), static_cast<double>(exact) / 32.0 + 1.0)
          << "seed " << seed << " p " << p << " exact " << exact << " got " << got;
    }
    // count_above works at bin resolution: between the exact counts above the bin's edges.
    const std::int64_t threshold = 125'000;
    const auto above = s.count_above(threshold);
    const auto exact_above = static_cast<std::uint64_t>(
        values.end() - std::upper_bound(values.begin(), values.end(), threshold));
    const auto above_bin = static_cast<std::uint64_t>(
        values.end() -
        std::upper_bound(values.begin(), values.end(), H::bin_upper(H::bin_of(threshold))));
    EXPECT_LE(above, exact_above) << "seed " << seed;
    EXPECT_EQ(above, above_bin) << "seed " << seed;
  }
}

// One thread records, another takes snapshots: counts never go backwards and the final
// snapshot holds every sample (ThreadSanitizer: no race).
TEST(RtHistogram, SnapshotsWhileRecording) {
  const std::uint64_t n = test::iterations(500'000);
  auto h = std::make_unique<LatencyHistogram>();
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 0; i < n; ++i) {
      h->record(static_cast<std::int64_t>(i % 100'000));
      if (i % 64 == 63) std::this_thread::yield();  // interleave with the reader
    }
    done.store(true, std::memory_order_release);
  });
  auto snap = std::make_unique<H>();
  std::uint64_t last = 0, backwards = 0, snapshots = 0;
  while (!done.load(std::memory_order_acquire)) {
    h->snapshot(*snap);
    ++snapshots;
    if (snap->count < last) ++backwards;
    last = snap->count;
    if (snap->count > 0 && (snap->min_ns > snap->max_ns)) ++backwards;
  }
  writer.join();
  h->snapshot(*snap);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(snap->count, n);
  EXPECT_EQ(snap->max_ns, static_cast<std::int64_t>(std::min<std::uint64_t>(n, 100'000) - 1));
  EXPECT_EQ(snap->min_ns, 0);
  EXPECT_GT(snapshots, 0u);
}

}  // namespace
}  // namespace dartcatch::runtime
