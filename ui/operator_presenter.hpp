#pragma once
// OperatorPresenter (issue 15 item 4, "a thin UI"): what stands between the operator window and
// the runtime::Engine. The window presents; the presenter talks to the engine — it owns it,
// sends the operator's commands, polls the snapshot once per UI frame (with the heartbeat) and
// says which commands the engine accepts in the state shown. It asks the catch supervisor's own
// rules (runtime::CatchSupervisor::command) for that, and common/cia402.hpp for the drive
// states: no widget decodes CiA 402 or copies which command is allowed where.
// Plain C++ (no Qt): the window tests and the presenter tests drive it directly.

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "runtime/catch_supervisor.hpp"
#include "runtime/engine_api.hpp"

namespace dartcatch::ui {

/// Which operator commands the engine would accept now (the window's buttons).
struct CommandStates {
  bool enable = false;
  bool disable = false;
  bool arm = false;  ///< also needs a target chosen (the window's picker)
  bool disarm = false;
  bool reset_fault = false;
  bool emergency_stop = true;  ///< never refused
  bool throw_now = false;      ///< the simulated player (a simulated engine only)
  bool operator==(const CommandStates&) const = default;
};

/// Whether the catch supervisor accepts operator command `c` in state `s` (in kFault: with the
/// stop in phase `phase`), asked of a runtime::CatchSupervisor brought into that state through
/// its own public commands — the engine's rules, not a copy. A valid target is used for kArm.
[[nodiscard]] bool supervisor_accepts(const runtime::CatchParams& params,
                                      runtime::OperatorCommand c, runtime::CatchState s,
                                      runtime::StopPhase phase = runtime::StopPhase::kDrivesOff);

/// The commands of the buttons in a snapshot's state (supervisor_accepts for each; throw_now:
/// the simulated player throws when ready or armed, `simulated` engines only).
[[nodiscard]] CommandStates command_states(const runtime::CatchParams& params,
                                           const runtime::Snapshot& snap, bool simulated,
                                           bool have_target);

/// The CiA 402 state of each axis, short names (common/cia402.hpp: "OE", "SOD", …).
[[nodiscard]] std::array<const char*, 6> drive_state_names(const runtime::Snapshot& snap);

class OperatorPresenter {
 public:
  /// What one UI frame got from the engine.
  struct Frame {
    runtime::Snapshot snapshot{};
    bool first = true;           ///< the first snapshot of this engine
    bool state_changed = false;  ///< state differs from the previous frame's (or first)
    runtime::CatchState before = runtime::CatchState::kDisabled;
  };

  explicit OperatorPresenter(std::unique_ptr<runtime::Engine> engine);
  ~OperatorPresenter();  ///< stops the engine (category-1 stop)
  OperatorPresenter(const OperatorPresenter&) = delete;
  OperatorPresenter& operator=(const OperatorPresenter&) = delete;

  [[nodiscard]] bool has_engine() const { return engine_ != nullptr; }
  [[nodiscard]] runtime::Engine& engine() { return *engine_; }
  /// Stops and destroys the engine in force, takes `engine` (null: none until the next).
  void set_engine(std::unique_ptr<runtime::Engine> engine);
  [[nodiscard]] const runtime::EngineInfo& info() const { return info_; }
  [[nodiscard]] const config::Config& config() const { return config_; }

  /// One UI frame: the heartbeat (the window shows life), then the latest snapshot. No engine:
  /// the last frame again.
  const Frame& poll();
  [[nodiscard]] const Frame& frame() const { return frame_; }
  /// A snapshot of this engine has been polled.
  [[nodiscard]] bool have_snapshot() const { return have_snapshot_; }
  [[nodiscard]] const runtime::Snapshot& snapshot() const { return frame_.snapshot; }

  /// The buttons for the state last polled.
  [[nodiscard]] CommandStates commands(bool have_target) const;
  /// Space: disarm when armed or tracking, arm when ready, else nothing (nullopt).
  [[nodiscard]] std::optional<runtime::OperatorCommand> arm_toggle() const;
  /// A target chosen while armed goes to the engine at once (disarm, arm on the new area).
  [[nodiscard]] bool retarget_on_choice() const;
  /// The robot is armed, tracking, catching or holding: closing the window stops it mid-task.
  [[nodiscard]] bool busy() const;

  // The operator's commands; refused with a reason when there is no engine (connecting).
  runtime::CommandResult enable();
  runtime::CommandResult disable();
  runtime::CommandResult arm(const model::TargetArea& target);
  runtime::CommandResult disarm();
  runtime::CommandResult emergency_stop();
  runtime::CommandResult reset_fault();
  runtime::CommandResult throw_now();
  runtime::CommandResult set_auto_throw(bool on, double period);
  runtime::CommandResult set_stay_armed(bool on);
  runtime::CommandResult set_darts_per_turn(int n);
  runtime::CommandResult pull_darts();
  runtime::CommandResult set_profile(const std::string& profile);
  runtime::CommandResult apply_tuning(const config::LoadedConfig& tuned);

 private:
  std::unique_ptr<runtime::Engine> engine_;
  runtime::EngineInfo info_;
  config::Config config_;
  Frame frame_;
  bool have_snapshot_ = false;
};

}  // namespace dartcatch::ui
