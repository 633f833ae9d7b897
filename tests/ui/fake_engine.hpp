#pragma once
// A scripted runtime::Engine for the window tests: the state machine of engine_api.hpp reduced
// to immediate transitions, every command recorded, snapshots and telemetry set by the test.
// Not a simulator: a "throw" simply reports a result the test chose (default: a hit).

#include <string>
#include <vector>

#include "runtime/engine_api.hpp"

namespace dartcatch::ui_test {

class FakeEngine : public runtime::Engine {
 public:
  explicit FakeEngine(config::Config config) : config_(std::move(config)) {
    snap.force_min = config_.controller.forces.tau_min;
    snap.force_max = config_.controller.forces.tau_max;
    snap.cable_force.setConstant(config_.controller.forces.tau_d);
    snap.control_rate = 1.0 / config_.controller.sample_time;
    snap.camera_rate = 360.0;
    snap.camera_latency = 0.004;
  }

  runtime::Snapshot snap;
  std::vector<runtime::TelemetrySample> telemetry;
  std::vector<std::string> commands;
  int heartbeats = 0;  ///< heartbeat() calls (the window's frame timer)
  model::TargetArea throw_hits{model::Ring::kMiss, 0};  ///< kMiss = hit the armed target

  runtime::EngineInfo info_{true, "fake engine (tests)", {}};
  io::RecorderHealth health;

  [[nodiscard]] runtime::EngineInfo info() const override { return info_; }
  [[nodiscard]] io::RecorderHealth recorder_health() const override { return health; }
  void start() override {}
  void stop() override {}
  [[nodiscard]] runtime::Snapshot snapshot() const override { return snap; }
  std::size_t drain_telemetry(std::span<runtime::TelemetrySample> out) override {
    const std::size_t n = std::min(out.size(), telemetry.size());
    std::copy_n(telemetry.begin(), n, out.begin());
    telemetry.erase(telemetry.begin(), telemetry.begin() + std::ptrdiff_t(n));
    return n;
  }
  runtime::CommandResult enable() override {
    return transition("enable", {runtime::CatchState::kDisabled}, runtime::CatchState::kReady);
  }
  runtime::CommandResult disable() override {
    return transition("disable", {runtime::CatchState::kReady, runtime::CatchState::kFault},
                      runtime::CatchState::kDisabled);
  }
  runtime::CommandResult arm(const model::TargetArea& t) override {
    // As the state machine: from ready, or while armed or tracking a change of target.
    auto r = transition(
        "arm " + model::to_string(t),
        {runtime::CatchState::kReady, runtime::CatchState::kArmed, runtime::CatchState::kTracking},
        snap.state == runtime::CatchState::kTracking ? runtime::CatchState::kTracking
                                                     : runtime::CatchState::kArmed);
    if (r.ok()) {
      snap.target_set = true;
      snap.target = t;
    }
    return r;
  }
  runtime::CommandResult disarm() override {
    auto r = transition("disarm", {runtime::CatchState::kArmed, runtime::CatchState::kTracking},
                        runtime::CatchState::kReady);
    if (r.ok()) snap.target_set = false;
    return r;
  }
  runtime::CommandResult set_stay_armed(bool on) override {
    commands.push_back(std::string("stay_armed ") + (on ? "on" : "off"));
    snap.stay_armed = on;
    return {};
  }
  void heartbeat() override { ++heartbeats; }
  runtime::CommandResult emergency_stop() override {
    commands.push_back("emergency_stop");
    snap.state = runtime::CatchState::kFault;
    snap.fault = runtime::FaultReason::kEmergencyStop;
    const char text[] = "operator emergency stop";
    std::copy(std::begin(text), std::end(text), snap.reason.begin());
    return {};
  }
  runtime::CommandResult reset_fault() override {
    auto r = transition("reset_fault", {runtime::CatchState::kFault}, runtime::CatchState::kReady);
    if (r.ok()) {
      snap.fault = runtime::FaultReason::kNone;
      snap.reason.fill(0);
    }
    return r;
  }
  runtime::CommandResult throw_now() override {
    commands.push_back("throw_now");
    if (snap.state != runtime::CatchState::kArmed && snap.state != runtime::CatchState::kReady) {
      return {runtime::CommandResult::Kind::kRefused, "no dart in hand"};
    }
    ++snap.throws;
    snap.last_throw.valid = true;
    snap.last_throw.index = snap.throws;
    snap.last_throw.target = snap.target;
    snap.last_throw.area = throw_hits.ring == model::Ring::kMiss ? snap.target : throw_hits;
    snap.last_throw.miss_distance = 0.0042;
    snap.last_throw.release_to_detection = 0.045;
    snap.last_throw.release_to_first_prediction = 0.09;
    snap.last_throw.release_to_settled = 0.29;
    snap.last_throw.release_to_impact = 0.38;
    if (snap.last_throw.area == snap.target) ++snap.hits;
    return {};
  }
  runtime::CommandResult set_darts_per_turn(int n) override {
    commands.push_back("darts_per_turn " + std::to_string(n));
    snap.darts_per_turn = n;
    return {};
  }
  runtime::CommandResult pull_darts() override {
    commands.push_back("pull_darts");
    snap.stuck_darts = 0;
    return {};
  }
  runtime::CommandResult set_auto_throw(bool on, double period) override {
    commands.push_back("auto_throw " + std::to_string(on) + " " + std::to_string(period));
    snap.auto_throw = on;
    return {};
  }
  runtime::CommandResult set_profile(const std::string& p) override {
    commands.push_back("profile " + p);
    return {};
  }
  [[nodiscard]] std::vector<std::string> profiles() const override {
    return {"amateur", "fast", "slow", "left_handed", "wild"};
  }
  runtime::CommandResult apply_tuning(const config::LoadedConfig& tuned) override {
    const config::Config& c = tuned.config;
    commands.push_back("apply_tuning");
    if (runtime::is_safe_state(snap.state)) {
      config_ = c;
      texts_ = tuned.texts;
      return {};
    }
    pending_ = c;
    snap.params_pending = true;
    return {runtime::CommandResult::Kind::kQueued, "applied when the board is at rest"};
  }
  [[nodiscard]] config::Config config() const override { return config_; }
  [[nodiscard]] io::ConfigTexts config_texts() const override { return texts_; }
  io::ConfigTexts texts_;

  config::Config pending_;

 private:
  runtime::CommandResult transition(const std::string& name,
                                    std::initializer_list<runtime::CatchState> from,
                                    runtime::CatchState to) {
    commands.push_back(name);
    for (runtime::CatchState s : from) {
      if (snap.state == s) {
        snap.state = to;
        return {};
      }
    }
    return {runtime::CommandResult::Kind::kRefused,
            std::string("not allowed in state ") + runtime::to_string(snap.state)};
  }
  config::Config config_;
};

}  // namespace dartcatch::ui_test
