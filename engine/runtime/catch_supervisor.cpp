#include "runtime/catch_supervisor.hpp"

#include <cmath>
#include <cstdio>

namespace dartcatch::runtime {

const char* to_string(CatchState s) {
  switch (s) {
    case CatchState::kDisabled:
      return "disabled";
    case CatchState::kEnabling:
      return "enabling";
    case CatchState::kReady:
      return "ready";
    case CatchState::kArmed:
      return "armed";
    case CatchState::kTracking:
      return "tracking";
    case CatchState::kCatching:
      return "catching";
    case CatchState::kHold:
      return "hold";
    case CatchState::kReturning:
      return "returning";
    case CatchState::kFault:
      return "fault";
  }
  return "?";
}

bool is_safe_state(CatchState s) {
  return s == CatchState::kDisabled || s == CatchState::kReady || s == CatchState::kFault;
}

const char* to_string(FaultReason r) {
  switch (r) {
    case FaultReason::kNone:
      return "none";
    case FaultReason::kEmergencyStop:
      return "emergency stop";
    case FaultReason::kController:
      return "controller safety reaction";
    case FaultReason::kCameraSilent:
      return "camera stream silent";
    case FaultReason::kDriveCommLost:
      return "drive communication lost";
    case FaultReason::kDriveFault:
      return "drive fault";
    case FaultReason::kOverruns:
      return "control overruns";
    case FaultReason::kEnableTimeout:
      return "drives did not enable";
    case FaultReason::kOperatorHeartbeat:
      return "operator heartbeat lost";
    case FaultReason::kShutdown:
      return "engine shutdown";
  }
  return "?";
}

const char* to_string(StopPhase p) {
  switch (p) {
    case StopPhase::kNone:
      return "none";
    case StopPhase::kDecelerating:
      return "decelerating";
    case StopPhase::kDrivesOff:
      return "drives off";
  }
  return "?";
}

const char* to_string(OperatorCommand c) {
  switch (c) {
    case OperatorCommand::kEnable:
      return "enable";
    case OperatorCommand::kDisable:
      return "disable";
    case OperatorCommand::kArm:
      return "arm";
    case OperatorCommand::kDisarm:
      return "disarm";
    case OperatorCommand::kEmergencyStop:
      return "emergency stop";
    case OperatorCommand::kResetFault:
      return "reset fault";
    case OperatorCommand::kShutdown:
      return "shutdown";
  }
  return "?";
}

CatchSupervisor::CatchSupervisor(const CatchParams& params) : params_(params) {
  out_.target = params_.home;
}

void CatchSupervisor::force_state(CatchState s) {
  out_.state = s;
  entered_ = now_;
  if (s != CatchState::kFault) {
    fault_ = FaultReason::kNone;
    reason_[0] = '\0';
    stop_phase_ = StopPhase::kNone;
    shutdown_ = false;
  }
}

void CatchSupervisor::enter(CatchState s, double t) {
  if (out_.state == s) return;
  out_.state = s;
  out_.state_changed = true;
  entered_ = t;
}

void CatchSupervisor::set_reason(FaultReason f, const char* text, int axis) {
  fault_ = f;
  if (axis >= 0) {
    std::snprintf(reason_.data(), reason_.size(), "%s (axis %d)", text, axis + 1);
  } else {
    std::snprintf(reason_.data(), reason_.size(), "%s", text);
  }
}

void CatchSupervisor::raise(FaultReason f, const char* text, int axis) {
  if (out_.state == CatchState::kFault) return;  // the first reason is kept
  rearm_ = false;
  set_reason(f, text, axis);
  begin_stop();
  enter(CatchState::kFault, now_);
}

void CatchSupervisor::begin_stop() {
  const CatchState s = out_.state;
  stop_began_ = now_;
  if (s == CatchState::kDisabled || s == CatchState::kEnabling) {
    stop_phase_ = StopPhase::kDrivesOff;  // nothing moves: never enable anything for a stop
    return;
  }
  stop_phase_ = StopPhase::kDecelerating;
  pending_stop_ = true;
}

void CatchSupervisor::step_stop(const SupervisorInput& in) {
  if (stop_phase_ != StopPhase::kDecelerating) return;
  const StopParams& p = params_.stop;
  const bool at_rest = in.control_mode == control::ControlMode::kStopped &&
                       in.velocity.head<2>().norm() < p.rest_speed &&
                       std::abs(in.velocity.z()) < p.rest_angular_speed;
  const bool link_lost = in.cycles_without_drive_data >= params_.watchdog.drive_timeout_cycles;
  // A faulted drive's winch is on its brake: five winches cannot stop the board under control
  // (tests: 900+ slack cycles), six brakes can — all off at once.
  if (at_rest || link_lost || in.drive_fault || in.time - stop_began_ >= p.max_time) {
    stop_phase_ = StopPhase::kDrivesOff;
  }
}

CommandResult::Kind CatchSupervisor::command(OperatorCommand c, const model::TargetArea& target,
                                             const char** why, double wait_phi) {
  using K = CommandResult::Kind;
  const CatchState s = out_.state;
  *why = "";
  switch (c) {
    case OperatorCommand::kEmergencyStop:
      if (s == CatchState::kFault && fault_ == FaultReason::kShutdown) {
        // During a shutdown: the stop goes on, but ends as a fault to be acknowledged.
        shutdown_ = false;
        set_reason(FaultReason::kEmergencyStop, "emergency stop by the operator", -1);
        return K::kAccepted;
      }
      raise(FaultReason::kEmergencyStop, "emergency stop by the operator");
      return K::kAccepted;
    case OperatorCommand::kShutdown:
      if (s == CatchState::kDisabled) return K::kAccepted;
      shutdown_ = true;
      if (s != CatchState::kFault)
        raise(FaultReason::kShutdown, "engine shutdown: controlled stop");
      return K::kAccepted;
    case OperatorCommand::kEnable:
      if (s != CatchState::kDisabled) {
        *why = "enable: the drives are already enabled";
        return K::kRefused;
      }
      enter(CatchState::kEnabling, now_);
      return K::kAccepted;
    case OperatorCommand::kDisable:
      if (s != CatchState::kReady && s != CatchState::kFault && s != CatchState::kEnabling) {
        *why = "disable: only when ready or in fault (the board must be at rest)";
        return K::kRefused;
      }
      if (s == CatchState::kFault && stop_phase_ == StopPhase::kDecelerating) {
        *why = "disable: the controlled stop is running; the drives go off when it is complete";
        return K::kRefused;
      }
      stop_phase_ = StopPhase::kNone;
      enter(CatchState::kDisabled, now_);
      return K::kAccepted;
    case OperatorCommand::kArm:
      if (!model::is_target(target)) {
        *why = "arm: not one of the 82 target areas";
        return K::kRefused;
      }
      // Change the target: while armed, or for the re-arm at home of a stay-armed turn.
      if (s == CatchState::kArmed || s == CatchState::kTracking ||
          (s == CatchState::kReturning && rearm_ && stay_armed_)) {
        target_ = target;
        target_set_ = true;
        return K::kAccepted;
      }
      if (s != CatchState::kReady) {
        *why = "arm: only when ready (board at home, drives on)";
        return K::kRefused;
      }
      target_ = target;
      target_set_ = true;
      pending_tracker_reset_ = true;
      out_.wait_phi = wait_phi;
      enter(CatchState::kArmed, now_);
      return K::kAccepted;
    case OperatorCommand::kDisarm:
      if (s == CatchState::kArmed || s == CatchState::kTracking) {
        pending_tracker_reset_ = true;
        enter(CatchState::kReady, now_);
        return K::kAccepted;
      }
      if (s == CatchState::kCatching || s == CatchState::kHold) {
        pending_tracker_reset_ = true;
        rearm_ = false;
        enter(CatchState::kReturning, now_);
        return K::kAccepted;
      }
      if (s == CatchState::kReturning && rearm_) {  // stay armed: not again at home
        rearm_ = false;
        return K::kAccepted;
      }
      *why = "disarm: not armed";
      return K::kRefused;
    case OperatorCommand::kResetFault:
      if (s != CatchState::kFault) {
        *why = "reset: there is no fault";
        return K::kRefused;
      }
      pending_clear_ = true;  // applied in step() once the stop is complete and the drives healthy
      return K::kQueued;
  }
  *why = "unknown command";
  return K::kRefused;
}

const SupervisorOutput& CatchSupervisor::step(const SupervisorInput& in) {
  now_ = in.time;
  out_.state_changed = false;
  out_.request_stop = false;
  out_.stop_reason = control::SafetyReason::kNone;
  out_.clear_controller_fault = false;
  out_.reset_tracker = false;
  out_.throw_finished = false;
  const double t = in.time;
  const CatchState s = out_.state;

  // Watchdogs and the controller's own safety reactions (any state but disabled).
  if (s != CatchState::kDisabled && s != CatchState::kFault) {
    const WatchdogParams& w = params_.watchdog;
    if (in.control_reason != control::SafetyReason::kNone &&
        in.control_reason != control::SafetyReason::kStopRequested) {
      raise(FaultReason::kController, control::to_string(in.control_reason));
    } else if (in.drive_fault) {
      raise(FaultReason::kDriveFault, "a drive reported a CiA 402 fault", in.drive_fault_axis);
    } else if (in.cycles_without_drive_data >= w.drive_timeout_cycles) {
      raise(FaultReason::kDriveCommLost, "no drive process data");
    } else if (in.consecutive_overruns >= w.max_consecutive_overruns) {
      raise(FaultReason::kOverruns, "control cycles overran their deadline repeatedly");
    } else if ((s == CatchState::kArmed || s == CatchState::kTracking ||
                s == CatchState::kCatching) &&
               (in.last_frame_time < 0.0 ? t - entered_ > w.camera_timeout
                                         : t - in.last_frame_time > w.camera_timeout)) {
      raise(FaultReason::kCameraSilent, "no camera frame within the timeout");
    } else if ((s == CatchState::kArmed || s == CatchState::kTracking ||
                s == CatchState::kCatching) &&
               in.operator_silent) {
      raise(FaultReason::kOperatorHeartbeat, "the front end sent no heartbeat within the timeout");
    } else if (s == CatchState::kEnabling && t - entered_ > w.enable_timeout) {
      raise(FaultReason::kEnableTimeout, "the drives did not reach operation enabled in time");
    }
  }

  if (in.frame_processed && in.tracker_status != tracking::TrackerStatus::kNoDart) {
    last_dart_seen_ = t;
  }

  // Between throws the board waits at home, turned for a turn's next dart (wait_phi: taken
  // while disabled or returning, and while armed before the throw; in ready only at an arm —
  // the player may be at the board; the control stage never lowers it for pulled darts).
  if (out_.state == CatchState::kDisabled || out_.state == CatchState::kEnabling ||
      out_.state == CatchState::kReturning || out_.state == CatchState::kArmed ||
      out_.state == CatchState::kTracking) {
    out_.wait_phi = in.wait_phi;
  }
  Pose waiting = params_.home;
  waiting.z() += out_.wait_phi;
  switch (out_.state) {
    case CatchState::kDisabled:
      out_.target = params_.home;
      // Disabled out of a fault (disable instead of reset): the controller's latched stop ends.
      out_.clear_controller_fault = in.control_mode == control::ControlMode::kStopped;
      break;
    case CatchState::kEnabling:
      if (in.drives_enabled) enter(CatchState::kReady, t);
      break;
    case CatchState::kReady:
      out_.target = waiting;
      break;
    case CatchState::kArmed:
      out_.target = waiting;
      if (in.frame_processed && in.tracker_status != tracking::TrackerStatus::kNoDart) {
        enter(CatchState::kTracking, t);
      }
      break;
    case CatchState::kTracking:
      out_.target = waiting;
      if (in.frame_processed && (in.tracker_events & tracking::kEventThrowDetected) != 0u) {
        timing_ = ThrowTiming{};
        timing_.detected = t;
        have_set_point_ = false;
        enter(CatchState::kCatching, t);
      } else if (t - last_dart_seen_ > params_.lost_dart_timeout) {
        pending_tracker_reset_ = true;
        enter(CatchState::kArmed, t);
      }
      break;
    case CatchState::kCatching:
      if (in.frame_processed && in.set_point_valid) {
        last_set_point_ = in.set_point;
        have_set_point_ = true;
        timing_.predicted_impact = in.predicted_impact_time;
        if (timing_.first_prediction < 0.0) timing_.first_prediction = t;
      }
      out_.target = have_set_point_ ? last_set_point_ : waiting;
      if (in.frame_processed && (in.tracker_events & tracking::kEventImpact) != 0u) {
        timing_.impact = t;
        enter(CatchState::kHold, t);
      } else if ((timing_.predicted_impact > 0.0 &&
                  t > timing_.predicted_impact + params_.impact_timeout) ||
                 (timing_.predicted_impact <= 0.0 && t - entered_ > 2.0)) {
        enter(CatchState::kHold, t);  // the dart vanished or missed the board: throw over
      }
      break;
    case CatchState::kHold:
      if (t - entered_ >= params_.hold_time) {
        out_.throw_finished = true;
        pending_tracker_reset_ = true;
        rearm_ = true;
        enter(CatchState::kReturning, t);
      }
      break;
    case CatchState::kReturning:
      out_.target = waiting;
      if (in.setpoint_at_rest &&
          (in.pose.head<2>() - params_.home.head<2>()).norm() < params_.home_tolerance) {
        // Stay armed: the next dart of the turn, at the same target unless re-armed meanwhile.
        const bool again = rearm_ && stay_armed_ && target_set_;
        rearm_ = false;
        if (again) pending_tracker_reset_ = true;
        enter(again ? CatchState::kArmed : CatchState::kReady, t);
      }
      break;
    case CatchState::kFault:
      step_stop(in);
      if (stop_phase_ != StopPhase::kDrivesOff) break;
      if (shutdown_ || (pending_clear_ && !in.drive_fault &&
                        in.cycles_without_drive_data < params_.watchdog.drive_timeout_cycles)) {
        // Stop complete: the fault is acknowledged (reset) or the engine shuts down. Disabled,
        // not ready: re-enabling the drives is the operator's deliberate act (IEC 60204-1
        // §9.2.5.4.2: resetting a stop must not restart the machine).
        pending_clear_ = shutdown_ = false;
        out_.clear_controller_fault = true;
        fault_ = FaultReason::kNone;
        reason_[0] = '\0';
        pending_tracker_reset_ = true;
        stop_phase_ = StopPhase::kNone;
        enter(CatchState::kDisabled, t);
      }
      break;
  }

  switch (out_.state) {
    case CatchState::kDisabled:
      out_.drives_on = false;
      break;
    case CatchState::kFault:
      out_.drives_on = stop_phase_ == StopPhase::kDecelerating;
      break;
    default:
      out_.drives_on = true;
      break;
  }
  out_.stop_phase = out_.state == CatchState::kFault ? stop_phase_ : StopPhase::kNone;
  if (pending_stop_) {
    pending_stop_ = false;
    out_.request_stop = true;
    out_.stop_reason = control::SafetyReason::kStopRequested;
  }
  if (pending_tracker_reset_) {
    pending_tracker_reset_ = false;
    out_.reset_tracker = true;
  }
  return out_;
}

}  // namespace dartcatch::runtime
