#include "ui/operator_presenter.hpp"

#include "common/cia402.hpp"
#include "common/session_log.hpp"

namespace dartcatch::ui {

using runtime::CatchState;
using runtime::CommandResult;
using runtime::OperatorCommand;
using runtime::StopPhase;

namespace {

CommandResult no_engine() { return {CommandResult::Kind::kRefused, "no engine (connecting)"}; }

}  // namespace

bool supervisor_accepts(const runtime::CatchParams& params, OperatorCommand c, CatchState s,
                        StopPhase phase) {
  runtime::CatchSupervisor probe(params);
  const model::TargetArea any_target{model::Ring::kTriple, 20};
  const char* why = "";
  if (s == CatchState::kFault) {
    // Into the fault through the supervisor's own stop: from ready the board decelerates
    // first, from disabled the drives are off at once.
    probe.force_state(phase == StopPhase::kDecelerating ? CatchState::kReady
                                                        : CatchState::kDisabled);
    (void)probe.command(OperatorCommand::kEmergencyStop, any_target, &why);
  } else {
    probe.force_state(s);
  }
  return probe.command(c, any_target, &why) != CommandResult::Kind::kRefused;
}

CommandStates command_states(const runtime::CatchParams& params, const runtime::Snapshot& snap,
                             bool simulated, bool have_target) {
  const auto accepts = [&](OperatorCommand c) {
    return supervisor_accepts(params, c, snap.state, snap.stop_phase);
  };
  CommandStates c;
  c.enable = accepts(OperatorCommand::kEnable);
  c.disable = accepts(OperatorCommand::kDisable);
  // Arm from ready; armed with a new area is a re-target (retarget_on_choice), not the button.
  c.arm = have_target && snap.state == CatchState::kReady && accepts(OperatorCommand::kArm);
  c.disarm = accepts(OperatorCommand::kDisarm);
  c.reset_fault = accepts(OperatorCommand::kResetFault);
  c.emergency_stop = true;
  // The simulated player's rule (SimulatedBackend::throw_now): a dart in hand when ready or armed.
  c.throw_now = simulated && (snap.state == CatchState::kReady || snap.state == CatchState::kArmed);
  return c;
}

std::array<const char*, 6> drive_state_names(const runtime::Snapshot& snap) {
  std::array<const char*, 6> names{};
  for (std::size_t i = 0; i < names.size(); ++i) {
    names[i] = cia402::short_name(cia402::state_of(snap.statusword[i]));
  }
  return names;
}

OperatorPresenter::OperatorPresenter(std::unique_ptr<runtime::Engine> engine) {
  set_engine(std::move(engine));
}

namespace {
void stop_engine(runtime::Engine& engine) {
  engine.stop();
  spdlog::info("engine stopped: {}", engine.info().description);
}
}  // namespace

OperatorPresenter::~OperatorPresenter() {
  if (engine_) stop_engine(*engine_);
}

void OperatorPresenter::set_engine(std::unique_ptr<runtime::Engine> engine) {
  if (engine_) stop_engine(*engine_);
  engine_ = std::move(engine);
  frame_ = {};
  have_snapshot_ = false;
  if (!engine_) return;
  info_ = engine_->info();
  config_ = engine_->config();
}

const OperatorPresenter::Frame& OperatorPresenter::poll() {
  if (!engine_) return frame_;
  engine_->heartbeat();  // the window shows life (runtime.yaml watchdog.operator_timeout)
  const runtime::Snapshot snap = engine_->snapshot();
  frame_.first = !have_snapshot_;
  frame_.state_changed = frame_.first || snap.state != frame_.snapshot.state;
  frame_.before = frame_.snapshot.state;
  frame_.snapshot = snap;
  have_snapshot_ = true;
  return frame_;
}

CommandStates OperatorPresenter::commands(bool have_target) const {
  return command_states(config_.runtime, frame_.snapshot, info_.simulated, have_target);
}

std::optional<OperatorCommand> OperatorPresenter::arm_toggle() const {
  const CatchState s = frame_.snapshot.state;
  if (s == CatchState::kArmed || s == CatchState::kTracking) return OperatorCommand::kDisarm;
  if (s == CatchState::kReady) return OperatorCommand::kArm;
  return std::nullopt;
}

bool OperatorPresenter::retarget_on_choice() const {
  return engine_ && frame_.snapshot.state == CatchState::kArmed;
}

bool OperatorPresenter::busy() const {
  if (!engine_) return false;
  const CatchState s = engine_->snapshot().state;
  return s == CatchState::kArmed || s == CatchState::kTracking || s == CatchState::kCatching ||
         s == CatchState::kHold;
}

CommandResult OperatorPresenter::enable() { return engine_ ? engine_->enable() : no_engine(); }
CommandResult OperatorPresenter::disable() { return engine_ ? engine_->disable() : no_engine(); }
CommandResult OperatorPresenter::arm(const model::TargetArea& target) {
  return engine_ ? engine_->arm(target) : no_engine();
}
CommandResult OperatorPresenter::disarm() { return engine_ ? engine_->disarm() : no_engine(); }
CommandResult OperatorPresenter::emergency_stop() {
  return engine_ ? engine_->emergency_stop() : no_engine();
}
CommandResult OperatorPresenter::reset_fault() {
  return engine_ ? engine_->reset_fault() : no_engine();
}
CommandResult OperatorPresenter::throw_now() {
  return engine_ ? engine_->throw_now() : no_engine();
}
CommandResult OperatorPresenter::set_auto_throw(bool on, double period) {
  return engine_ ? engine_->set_auto_throw(on, period) : no_engine();
}
CommandResult OperatorPresenter::set_stay_armed(bool on) {
  return engine_ ? engine_->set_stay_armed(on) : no_engine();
}
CommandResult OperatorPresenter::set_darts_per_turn(int n) {
  return engine_ ? engine_->set_darts_per_turn(n) : no_engine();
}
CommandResult OperatorPresenter::pull_darts() {
  return engine_ ? engine_->pull_darts() : no_engine();
}
CommandResult OperatorPresenter::set_profile(const std::string& profile) {
  return engine_ ? engine_->set_profile(profile) : no_engine();
}
CommandResult OperatorPresenter::apply_tuning(const config::LoadedConfig& tuned) {
  return engine_ ? engine_->apply_tuning(tuned) : no_engine();
}

}  // namespace dartcatch::ui
