#pragma once
// Fixed-size latency histogram written by one real-time thread, read by any other thread
// (docs/runtime.md "Latency histograms"): wake latency (actual wake − deadline) and cycle time.
//
// Log-linear bins over nanoseconds: values below 32 ns have a bin each; above, every octave
// [2^e, 2^(e+1)) is split into 32 equal bins, so a bin is at most 1/32 ≈ 3.1 % of its value wide,
// up to 2^36 ns ≈ 69 s (larger values land in the last bin; max() stays exact). 1,024 bins of
// relaxed atomics (8 KiB) inside the object: recording is a few instructions, no allocation, no
// lock, no system call. A reader takes a snapshot() that is "consistent enough": each counter is
// read atomically, but a record() running concurrently may be half in it (count vs. bins may
// differ by one). Percentiles of a snapshot are computed from its bins, so they are
// self-consistent.
//
// record(): real-time safe, writer thread only (one writer). snapshot(): any thread.

#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace dartcatch::runtime {

/// A plain copy of a LatencyHistogram (8 KiB: fine on a non-real-time thread's stack).
struct HistogramSnapshot {
  static constexpr int kSubBits = 5;  ///< 2^5 = 32 bins per octave
  static constexpr std::size_t kSub = std::size_t{1} << kSubBits;
  static constexpr int kMaxExponent = 35;  ///< last octave [2^35, 2^36) ns
  static constexpr std::size_t kBins = kSub + (kMaxExponent - kSubBits + 1) * kSub;  // 1024

  std::array<std::uint64_t, kBins> bins{};
  std::uint64_t count = 0;  ///< sum of bins
  std::int64_t sum_ns = 0;  ///< sum of the recorded values [ns] (for the mean)
  std::int64_t min_ns = 0;  ///< smallest value [ns] (0 if empty)
  std::int64_t max_ns = 0;  ///< largest value [ns] (0 if empty)

  /// Bin of a value [ns]; negative values count as 0.
  [[nodiscard]] static constexpr std::size_t bin_of(std::int64_t value_ns) noexcept {
    if (value_ns < static_cast<std::int64_t>(kSub))
      return value_ns < 0 ? 0 : static_cast<std::size_t>(value_ns);
    const auto v = static_cast<std::uint64_t>(value_ns);
    const int e = std::bit_width(v) - 1;  // 2^e <= v < 2^(e+1), e >= kSubBits
    if (e > kMaxExponent) return kBins - 1;
    const std::size_t sub = static_cast<std::size_t>(v >> (e - kSubBits)) & (kSub - 1);
    return kSub + static_cast<std::size_t>(e - kSubBits) * kSub + sub;
  }
  /// Smallest value of bin `b` [ns].
  [[nodiscard]] static constexpr std::int64_t bin_lower(std::size_t b) noexcept {
    if (b < kSub) return static_cast<std::int64_t>(b);
    const std::size_t octave = (b - kSub) / kSub;  // e - kSubBits
    const std::size_t sub = (b - kSub) % kSub;
    return static_cast<std::int64_t>((kSub + sub) << octave);
  }
  /// Largest value of bin `b` [ns] (the last bin: unbounded, reported as max_ns).
  [[nodiscard]] static constexpr std::int64_t bin_upper(std::size_t b) noexcept {
    if (b < kSub) return static_cast<std::int64_t>(b);
    const std::size_t octave = (b - kSub) / kSub;
    return bin_lower(b) + (std::int64_t{1} << octave) - 1;
  }

  /// The value below which a fraction `p` ∈ [0, 1] of the samples lie [ns]: the upper edge of
  /// the bin holding the ⌈p·count⌉-th sample, clamped to [min_ns, max_ns] (so percentile(1) ==
  /// max_ns, and the error is at most one bin width, ≤ 3.1 %). 0 if empty.
  [[nodiscard]] std::int64_t percentile(double p) const noexcept;
  [[nodiscard]] std::int64_t p50() const noexcept { return percentile(0.50); }
  [[nodiscard]] std::int64_t p99() const noexcept { return percentile(0.99); }
  [[nodiscard]] std::int64_t p999() const noexcept { return percentile(0.999); }
  /// Mean [ns] (0 if empty).
  [[nodiscard]] double mean() const noexcept {
    return count == 0 ? 0.0 : static_cast<double>(sum_ns) / static_cast<double>(count);
  }
  /// Samples strictly above `threshold_ns` (bin resolution: counts whole bins above the bin
  /// holding threshold_ns).
  [[nodiscard]] std::uint64_t count_above(std::int64_t threshold_ns) const noexcept;
};

class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = HistogramSnapshot::kBins;

  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;

  /// Adds one sample [ns]. Writer thread only (single writer: plain load + store, no RMW).
  /// Real-time safe.
  void record(std::int64_t value_ns) noexcept {
    const std::size_t b = HistogramSnapshot::bin_of(value_ns);
    bump(bins_[b], 1);
    bump(count_, 1);
    sum_.store(sum_.load(std::memory_order_relaxed) + value_ns, std::memory_order_relaxed);
    if (value_ns < min_.load(std::memory_order_relaxed)) {
      min_.store(value_ns, std::memory_order_relaxed);
    }
    if (value_ns > max_.load(std::memory_order_relaxed)) {
      max_.store(value_ns, std::memory_order_relaxed);
    }
  }

  /// Number of samples recorded (relaxed; any thread).
  [[nodiscard]] std::uint64_t count() const noexcept {
    return count_.load(std::memory_order_relaxed);
  }
  /// Largest sample so far [ns] (relaxed; any thread). 0 if empty.
  [[nodiscard]] std::int64_t max() const noexcept {
    return count() == 0 ? 0 : max_.load(std::memory_order_relaxed);
  }

  /// A copy of the counters; any thread. Not real-time safe only in that it copies 8 KiB.
  [[nodiscard]] HistogramSnapshot snapshot() const noexcept;
  /// Fills `out` (same as snapshot(), for callers that keep one snapshot buffer around).
  void snapshot(HistogramSnapshot& out) const noexcept;

  /// Clears all counters. Only while no thread records (e.g. before an executor starts).
  void reset() noexcept;

 private:
  static void bump(std::atomic<std::uint64_t>& a, std::uint64_t n) noexcept {
    a.store(a.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }

  std::array<std::atomic<std::uint64_t>, kBins> bins_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> sum_{0};
  std::atomic<std::int64_t> min_{std::numeric_limits<std::int64_t>::max()};
  std::atomic<std::int64_t> max_{std::numeric_limits<std::int64_t>::min()};
};

}  // namespace dartcatch::runtime
