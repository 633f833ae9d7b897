#include "runtime/tuning_handover.hpp"

#include <utility>

namespace dartcatch::runtime {

TuningHandover::TuningHandover(const config::Config& in_force, io::ConfigTexts texts)
    : in_force_(in_force), texts_(std::move(texts)) {}

TuningHandover::~TuningHandover() {
  for (std::atomic<PreparedTuning*>* slot : {&offered_slot_, &tracker_slot_, &applied_slot_}) {
    delete slot->exchange(nullptr);
  }
}

void TuningHandover::offer(std::unique_ptr<PreparedTuning> tuning, io::ConfigTexts texts) {
  const std::lock_guard lock(mutex_);
  pending_texts_ = std::move(texts);
  delete offered_slot_.exchange(tuning.release(), std::memory_order_acq_rel);
  pending_.store(true);
}

config::Config TuningHandover::config() const {
  const std::lock_guard lock(mutex_);
  return in_force_;
}

io::ConfigTexts TuningHandover::texts() const {
  const std::lock_guard lock(mutex_);
  return texts_;
}

PreparedTuning* TuningHandover::take(bool allowed) noexcept {
  if (!allowed || offered_slot_.load(std::memory_order_relaxed) == nullptr || in_flight()) {
    return nullptr;
  }
  return offered_slot_.exchange(nullptr, std::memory_order_acq_rel);
}

bool TuningHandover::collect() {
  PreparedTuning* done = applied_slot_.load(std::memory_order_acquire);
  if (done == nullptr) return false;
  bool texts_changed = false;
  {
    const std::lock_guard lock(mutex_);
    // Only the tuned parts (prepare_tuning): the rest stays the configuration the engine runs.
    in_force_.motion = done->config.motion;
    in_force_.shaper = done->config.shaper;
    in_force_.rotation = done->config.rotation;
    in_force_.observer = done->config.observer;
    if (!pending_texts_.empty()) {
      texts_ = pending_texts_;
      texts_changed = true;
    }
    if (offered_slot_.load() == nullptr) pending_.store(false);
  }
  applied_slot_.store(nullptr, std::memory_order_release);  // the next handover may begin
  delete done;  // the replaced tracker and shaper filter
  return texts_changed;
}

}  // namespace dartcatch::runtime
