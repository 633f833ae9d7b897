#pragma once
// Live tuning handed from a front end to the running real-time threads without stopping them
// (docs/runtime.md "Live tuning"). One prepared set (catch_stages.hpp PreparedTuning) travels
// through three atomic slots, each owned by one side at a time:
//
//   front end ──offer()──▶ control thread ──take()──▶ tracking thread ──for_tracker()──▶
//   service thread ──collect()── puts the configuration in force and frees what was replaced.
//
// The real-time sides are wait-free and never allocate or free; the newest offer wins.

#include <atomic>
#include <memory>
#include <mutex>

#include "config/config.hpp"
#include "io/config_texts.hpp"
#include "runtime/catch_stages.hpp"

namespace dartcatch::runtime {

class TuningHandover {
 public:
  explicit TuningHandover(const config::Config& in_force, io::ConfigTexts texts);
  ~TuningHandover();  ///< frees a set still in a slot (the threads have stopped)
  TuningHandover(const TuningHandover&) = delete;
  TuningHandover& operator=(const TuningHandover&) = delete;

  // ---- front end ----------------------------------------------------------------------------
  /// Queues a prepared set and the configuration texts it came from; replaces a set the
  /// control thread has not taken yet.
  void offer(std::unique_ptr<PreparedTuning> tuning, io::ConfigTexts texts);
  /// A set offered and not yet in force.
  [[nodiscard]] bool pending() const noexcept { return pending_.load(); }
  /// The configuration and texts in force (the newest collected set).
  [[nodiscard]] config::Config config() const;
  [[nodiscard]] io::ConfigTexts texts() const;

  // ---- control thread (wait-free) -------------------------------------------------------------
  /// The offered set, to apply now (ControlStage::apply_tuning) — only when `allowed` (a safe
  /// state at a cycle boundary) and no earlier set is still travelling; nullptr otherwise. The
  /// caller passes it on with to_tracker().
  [[nodiscard]] PreparedTuning* take(bool allowed) noexcept;
  void to_tracker(PreparedTuning* tuning) noexcept {
    tracker_slot_.store(tuning, std::memory_order_release);
  }
  /// A taken set has not reached collect() yet.
  [[nodiscard]] bool in_flight() const noexcept {
    return tracker_slot_.load(std::memory_order_acquire) != nullptr ||
           applied_slot_.load(std::memory_order_acquire) != nullptr;
  }

  // ---- tracking thread (wait-free) ------------------------------------------------------------
  /// The set to apply at this frame boundary (TrackingStage::apply_tuning), or nullptr; hand it
  /// on with applied().
  [[nodiscard]] PreparedTuning* for_tracker() noexcept {
    return tracker_slot_.exchange(nullptr, std::memory_order_acq_rel);
  }
  void applied(PreparedTuning* tuning) noexcept {
    applied_slot_.store(tuning, std::memory_order_release);
  }

  // ---- service thread -----------------------------------------------------------------------
  /// Puts an applied set in force and frees what it replaced; returns true when the texts in
  /// force changed (the throw logs written from now on carry them).
  bool collect();

 private:
  mutable std::mutex mutex_;
  config::Config in_force_;        ///< mutex_
  io::ConfigTexts texts_;          ///< mutex_
  io::ConfigTexts pending_texts_;  ///< mutex_: the files of the newest offer
  std::atomic<bool> pending_{false};
  std::atomic<PreparedTuning*> offered_slot_{nullptr};
  std::atomic<PreparedTuning*> tracker_slot_{nullptr};
  std::atomic<PreparedTuning*> applied_slot_{nullptr};
};

}  // namespace dartcatch::runtime
