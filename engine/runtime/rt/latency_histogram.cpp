#include "runtime/rt/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace dartcatch::runtime {

std::int64_t HistogramSnapshot::percentile(double p) const noexcept {
  if (count == 0) return 0;
  p = std::clamp(p, 0.0, 1.0);
  // The rank of the sample asked for, 1-based: ⌈p·count⌉, at least 1.
  auto rank = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count)));
  rank = std::clamp<std::uint64_t>(rank, 1, count);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins[b];
    if (seen >= rank) {
      const std::int64_t upper = b + 1 == kBins ? max_ns : bin_upper(b);
      return std::clamp(upper, min_ns, max_ns);
    }
  }
  return max_ns;
}

std::uint64_t HistogramSnapshot::count_above(std::int64_t threshold_ns) const noexcept {
  std::uint64_t n = 0;
  for (std::size_t b = bin_of(threshold_ns) + 1; b < kBins; ++b) n += bins[b];
  return n;
}

void LatencyHistogram::snapshot(HistogramSnapshot& out) const noexcept {
  std::uint64_t total = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    out.bins[b] = bins_[b].load(std::memory_order_relaxed);
    total += out.bins[b];
  }
  out.count = total;
  out.sum_ns = sum_.load(std::memory_order_relaxed);
  if (total == 0) {
    out.min_ns = 0;
    out.max_ns = 0;
    return;
  }
  out.min_ns = min_.load(std::memory_order_relaxed);
  out.max_ns = max_.load(std::memory_order_relaxed);
  // A record() in flight may have bumped a bin but not yet min/max: keep the snapshot ordered.
  if (out.min_ns > out.max_ns) out.min_ns = out.max_ns;
}

HistogramSnapshot LatencyHistogram::snapshot() const noexcept {
  HistogramSnapshot s;
  snapshot(s);
  return s;
}

void LatencyHistogram::reset() noexcept {
  for (auto& b : bins_) b.store(0, std::memory_order_relaxed);
  count_.store(0, std::memory_order_relaxed);
  sum_.store(0, std::memory_order_relaxed);
  min_.store(std::numeric_limits<std::int64_t>::max(), std::memory_order_relaxed);
  max_.store(std::numeric_limits<std::int64_t>::min(), std::memory_order_relaxed);
}

}  // namespace dartcatch::runtime
