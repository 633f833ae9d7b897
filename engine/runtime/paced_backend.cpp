#include "runtime/paced_backend.hpp"

#include <stdexcept>

namespace dartcatch::runtime {

PacedBackend::PacedBackend(EngineHardware parts) : hw_(std::move(parts)) {
  if (!hw_.clock || !hw_.drives || !hw_.cameras) {
    throw std::invalid_argument("engine hardware: a clock, drives and cameras are required");
  }
  info_.simulated = hw_.simulated;
  info_.description = hw_.simulated
                          ? "embedded simulator (" + hw_.cameras->describe() + ")"
                          : "robot: " + hw_.cameras->describe() + ", " + hw_.drives->describe();
}

void PacedBackend::start() {
  if (active_) return;
  hw_.drives->activate();
  hw_.cameras->activate();
  active_ = true;
}

void PacedBackend::stop() {
  if (!active_) return;
  hw_.cameras->deactivate();
  hw_.drives->deactivate();
  active_ = false;
}

CommandResult::Kind PacedBackend::throw_now(CatchState state, const model::TargetArea& aim,
                                            const char** why) {
  if (!hw_.player) {
    *why = "no simulated player: this engine drives a robot (a person throws)";
    return CommandResult::Kind::kRefused;
  }
  return hw_.player->throw_now(state, aim, why);
}

CommandResult::Kind PacedBackend::pull_darts(const char** why) {
  if (!hw_.player) {
    *why = "pull: on a robot the player pulls the darts by hand (the cameras see them go)";
    return CommandResult::Kind::kRefused;
  }
  return hw_.player->pull_darts(why);
}

CommandResult PacedBackend::set_profile(const std::string& profile) {
  if (!hw_.player) {
    return {CommandResult::Kind::kRefused, "no simulated player: this engine drives a robot"};
  }
  return hw_.player->set_profile(profile);
}

}  // namespace dartcatch::runtime
