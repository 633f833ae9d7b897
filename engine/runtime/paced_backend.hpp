#pragma once
// The paced engine's view of its hardware (paced_engine.hpp): the parts of EngineHardware
// (hardware.hpp) behind the calls the engine makes, with their lifecycle.

#include <memory>
#include <string>
#include <vector>

#include "io/log/throw_log.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/hardware.hpp"
#include "runtime/rt/executor.hpp"

namespace dartcatch::runtime {

/// The engine's view of its hardware (hardware.hpp): the parts of EngineHardware behind the
/// calls the engine makes. Where a robot has no part (player, truth), the call does what a
/// robot does: nothing, no truth, a refusal with the reason. Threads and real-time safety as
/// documented on the parts.
class PacedBackend {
 public:
  explicit PacedBackend(EngineHardware parts);
  ~PacedBackend() { stop(); }
  PacedBackend(const PacedBackend&) = delete;
  PacedBackend& operator=(const PacedBackend&) = delete;

  [[nodiscard]] EngineInfo info() const { return info_; }  ///< any thread (immutable)
  /// The tracking thread the cameras wake (before start()).
  void set_frame_wake(EventThread* wake) { hw_.cameras->set_frame_wake(wake); }
  /// activate(): before the engine's threads start; deactivate(): after they stopped.
  void start();
  void stop();

  [[nodiscard]] double time() const { return hw_.clock->time(); }
  [[nodiscard]] const cia402::TxArray& feedback(bool& fresh, bool& link_ok) {
    return hw_.drives->read(fresh, link_ok);
  }
  void command(const cia402::RxArray& rx) { hw_.drives->write(rx); }
  [[nodiscard]] bool poll_frame(CameraFrame& out, std::int64_t& handed_ns) {
    return hw_.cameras->poll_frame(out, handed_ns);
  }
  [[nodiscard]] bool camera_link_ok() const { return hw_.cameras->link_ok(); }
  [[nodiscard]] std::uint64_t camera_frames_dropped() const {
    return hw_.cameras->frames_dropped();
  }

  void fill_truth(Snapshot& s) const {
    if (hw_.truth) hw_.truth->fill_truth(s);
  }
  void fill_truth(io::CycleSample& c) const {
    if (hw_.truth) hw_.truth->fill_truth(c);
  }
  void fill_truth(io::FrameSample& f) const {
    if (hw_.truth) hw_.truth->fill_truth(f);
  }
  [[nodiscard]] double frame_displacement() const {
    return hw_.truth ? hw_.truth->frame_displacement() : 0.0;
  }
  void reset(const Pose& home) {
    if (hw_.truth) hw_.truth->reset(home);
  }

  CommandResult::Kind throw_now(CatchState state, const model::TargetArea& aim, const char** why);
  PlayerStatus after_cycle(const ControlRecord& rec) {
    return hw_.player ? hw_.player->after_cycle(rec) : PlayerStatus{};
  }
  [[nodiscard]] BackendOutcome outcome() const {
    return hw_.player ? hw_.player->outcome() : BackendOutcome{};
  }
  void set_darts_per_turn(int n) {
    if (hw_.player) hw_.player->set_darts_per_turn(n);
  }
  [[nodiscard]] int darts_per_turn() const { return hw_.player ? hw_.player->darts_per_turn() : 1; }
  CommandResult::Kind pull_darts(const char** why);
  CommandResult set_profile(const std::string& profile);
  [[nodiscard]] std::vector<std::string> profiles() const {
    return hw_.player ? hw_.player->profiles() : std::vector<std::string>{};
  }
  [[nodiscard]] const char* profile() const { return hw_.player ? hw_.player->profile() : ""; }

 private:
  EngineHardware hw_;
  EngineInfo info_;
  bool active_ = false;
};

}  // namespace dartcatch::runtime
