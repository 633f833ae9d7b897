#pragma once
// Bounded single-producer / single-consumer ring (docs/runtime.md "Ring"): telemetry from the
// control cycle to the logger and the UI, camera frames from the NatNet receiver to tracking.
//
// push() never blocks and never allocates: when the ring is full the element is dropped and
// counted (drops()), the consumer decides how to show that. Elements arrive in order, each once.
// Capacity N (a power of two) is fixed at compile time; the storage lives inside the object (make
// large rings members of a heap-allocated owner, not stack variables).
//
//   SpscRing<TelemetrySample, 4096> ring;
//   // producer (control cycle):       // consumer (logger thread):
//   ring.push(sample);                 TelemetrySample s; while (ring.pop(s)) write(s);
//
// Real-time safe on both sides (wait-free). Exactly one producer thread and one consumer thread.
// The classic Lamport ring with acquire/release indices, each side caching the other's index so
// that the shared cache line is touched only when the cached value says full/empty.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "runtime/rt/mailbox.hpp"  // kCacheLine

namespace dartcatch::runtime {

template <class T, std::size_t N>
requires(N >= 2 && (N & (N - 1)) == 0 && std::is_copy_assignable_v<T> &&
         std::is_default_constructible_v<T>) class SpscRing {
 public:
  static constexpr std::size_t kCapacity = N;

  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // ---- producer side ------------------------------------------------------------------------

  /// Appends `value`; returns false (and counts a drop) if the ring is full. Producer only.
  bool push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ == N) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ == N) {
        drops_.store(drops_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    buffer_[head & kMask] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // ---- consumer side ------------------------------------------------------------------------

  /// Removes the oldest element into `out`; returns false if the ring is empty. Consumer only.
  bool pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = buffer_[tail & kMask];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  /// Pops at most `max` elements, calling `sink(const T&)` for each; returns how many.
  /// Consumer only. Bounded by `max` (and by N).
  template <class Sink>
  std::size_t drain(Sink&& sink, std::size_t max = N) {
    std::size_t n = 0;
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    const std::size_t available = head - tail;
    const std::size_t count = available < max ? available : max;
    for (; n < count; ++n) sink(buffer_[(tail + n) & kMask]);
    tail_.store(tail + count, std::memory_order_release);
    head_cache_ = head;
    return n;
  }

  // ---- any thread (statistics; approximate while both sides run) ------------------------------

  /// Elements waiting to be popped.
  [[nodiscard]] std::size_t size() const noexcept {
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    const std::size_t head = head_.load(std::memory_order_acquire);
    return head >= tail ? head - tail : 0;
  }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  /// Elements pushed successfully so far.
  [[nodiscard]] std::uint64_t pushed() const noexcept {
    return head_.load(std::memory_order_relaxed);
  }
  /// Elements dropped by push() because the ring was full.
  [[nodiscard]] std::uint64_t drops() const noexcept {
    return drops_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::size_t kMask = N - 1;

  alignas(kCacheLine) std::atomic<std::size_t> head_{0};  ///< next slot to write (producer)
  std::size_t tail_cache_ = 0;                            ///< producer's copy of tail_
  std::atomic<std::uint64_t> drops_{0};
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};  ///< next slot to read (consumer)
  std::size_t head_cache_ = 0;                            ///< consumer's copy of head_
  alignas(kCacheLine) std::array<T, N> buffer_{};
};

}  // namespace dartcatch::runtime
