#pragma once
// Lock-free latest-value mailbox between exactly one writer thread and one reader thread
// (docs/runtime.md "Mailbox"): tracking → control set-points, control → UI snapshots.
//
// A triple buffer: three slots, one owned by the writer, one by the reader, one "in the middle".
// The writer fills its slot and swaps it with the middle one (one atomic exchange); the reader, if
// the middle slot holds something newer than its own, swaps its slot with the middle one. Both
// sides are wait-free (no retry loop, no lock, no allocation, no system call): the writer never
// blocks, however slow the reader is, and the reader always gets the newest *complete* value.
// Values the reader did not fetch in time are overwritten (latest-value semantics; the skipped
// count is visible through the sequence numbers).
//
//   Mailbox<Setpoint> box;
//   // writer thread:                 // reader thread (control cycle):
//   box.write(setpoint);              if (box.fetch()) use(box.value(), box.sequence());
//
// Real-time safe on both sides. Exactly one writer thread and one reader thread at a time
// (different threads may take a role over with a happens-before hand-over, e.g. thread start).
// ThreadSanitizer-clean: the slot index is handed over with acquire/release exchanges.

#include <array>
#include <atomic>
#include <cstdint>
#include <new>
#include <type_traits>

namespace dartcatch::runtime {

/// Cache-line size used to keep writer and reader state apart [bytes].
inline constexpr std::size_t kCacheLine = 64;

/// T: a plain value whose copy does not allocate (fixed-size Eigen members are fine; they are
/// not "trivially copyable" in the type-trait sense, hence the weaker constraint).
template <class T>
requires std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>
class Mailbox {
 public:
  Mailbox() = default;
  /// All three slots start as `initial` (what value() returns before the first fetch()).
  explicit Mailbox(const T& initial) {
    for (Slot& s : slots_) s.value = initial;
  }
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;

  // ---- writer side --------------------------------------------------------------------------

  /// Publishes `value` (copied). Writer thread only. Wait-free.
  void write(const T& value) noexcept {
    slots_[writer_].value = value;
    commit();
  }
  /// In-place writing of a large value: fill `begin_write()`, then `commit()`. The slot holds
  /// an older value (not necessarily the last written one): overwrite every field you publish.
  [[nodiscard]] T& begin_write() noexcept { return slots_[writer_].value; }
  /// Publishes the slot returned by begin_write(). Writer thread only. Wait-free.
  void commit() noexcept {
    slots_[writer_].sequence = ++written_;
    const std::uint8_t previous =
        middle_.exchange(static_cast<std::uint8_t>(writer_ | kFresh), std::memory_order_acq_rel);
    writer_ = previous & kIndexMask;
    writes_.store(written_, std::memory_order_relaxed);
  }

  // ---- reader side --------------------------------------------------------------------------

  /// Takes over the newest complete value if one arrived since the last fetch(); returns whether
  /// it did. Reader thread only. Wait-free.
  bool fetch() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(reader_, std::memory_order_acq_rel);
    reader_ = previous & kIndexMask;
    return true;
  }
  /// The value taken over by the last successful fetch() (or the initial value). Reader only.
  [[nodiscard]] const T& value() const noexcept { return slots_[reader_].value; }
  /// Sequence number of value(): 1 for the first write, +1 per write; 0 = nothing fetched yet.
  /// A jump by more than one between fetches counts the values the reader never saw.
  [[nodiscard]] std::uint64_t sequence() const noexcept { return slots_[reader_].sequence; }
  /// fetch() + copy: `out`/`sequence` get the newest value fetched so far (unchanged if nothing
  /// was ever written); returns whether it is new since the last fetch. Reader thread only.
  bool read(T& out, std::uint64_t& sequence_number) noexcept {
    const bool fresh = fetch();
    if (sequence() != 0) {
      out = value();
      sequence_number = sequence();
    }
    return fresh;
  }

  // ---- any thread ---------------------------------------------------------------------------

  /// Number of writes so far (statistics; relaxed).
  [[nodiscard]] std::uint64_t writes() const noexcept {
    return writes_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;  ///< the middle slot has not been fetched yet

  struct alignas(kCacheLine) Slot {
    T value{};
    std::uint64_t sequence = 0;
  };

  std::array<Slot, 3> slots_{};
  alignas(kCacheLine) std::atomic<std::uint8_t> middle_{1};  ///< index of the middle slot | fresh
  alignas(kCacheLine) std::uint8_t writer_ = 0;  ///< writer's own slot (writer thread only)
  std::uint64_t written_ = 0;                    ///< writer's count (writer thread only)
  std::atomic<std::uint64_t> writes_{0};
  alignas(kCacheLine) std::uint8_t reader_ = 2;  ///< reader's own slot (reader thread only)
};

}  // namespace dartcatch::runtime
