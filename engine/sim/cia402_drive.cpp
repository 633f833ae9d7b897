#include "sim/cia402_drive.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace dartcatch::sim {

using cia402::State;

std::uint16_t error_code(Fault f) {
  switch (f) {
    case Fault::kNone:
      return 0x0000;
    case Fault::kOverTorque:
      return cia402::kErrorExcessTorque;
    case Fault::kOverSpeed:
      return cia402::kErrorVelocity;
    case Fault::kCommunication:
      return cia402::kErrorCommunication;
  }
  return cia402::kErrorGeneric;
}

const char* to_string(Fault f) {
  switch (f) {
    case Fault::kNone:
      return "none";
    case Fault::kOverTorque:
      return "overtorque";
    case Fault::kOverSpeed:
      return "overspeed";
    case Fault::kCommunication:
      return "communication";
  }
  return "?";
}

FaultCommand parse_fault_command(std::string_view text) {
  static constexpr const char* kSyntax =
      "expected 'axis N FAULT' with N in 1..6 and FAULT one of overtorque, overspeed, "
      "communication (or watchdog)";
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  const std::string quoted = "fault command '" + std::string(text) + "': ";
  if (words.size() != 3) {
    throw std::invalid_argument(quoted + "has " + std::to_string(words.size()) + " words; " +
                                kSyntax);
  }
  if (words[0] != "axis") {
    throw std::invalid_argument(quoted + "'" + std::string(words[0]) + "' is not 'axis'; " +
                                kSyntax);
  }
  int axis = 0;
  const auto [end, ec] = std::from_chars(words[1].data(), words[1].data() + words[1].size(), axis);
  if (ec != std::errc() || end != words[1].data() + words[1].size() || axis < 1 ||
      axis > cia402::kAxes) {
    throw std::invalid_argument(quoted + "axis '" + std::string(words[1]) +
                                "' is not a number in 1..6; " + kSyntax);
  }
  FaultCommand c;
  c.axis = axis - 1;
  if (words[2] == "overtorque") {
    c.fault = Fault::kOverTorque;
  } else if (words[2] == "overspeed") {
    c.fault = Fault::kOverSpeed;
  } else if (words[2] == "communication" || words[2] == "watchdog") {
    c.fault = Fault::kCommunication;
  } else {
    throw std::invalid_argument(quoted + "unknown fault '" + std::string(words[2]) + "'; " +
                                kSyntax);
  }
  return c;
}

// ---------------------------------------------------------------------------------------------

Cia402Drive::Cia402Drive(const DriveParams& params) : params_(params) {
  if (!(params.torque_loop_rate > 0.0) || !(params.time_constant > 0.0) ||
      !(params.peak_torque > 0.0) || !(params.torque_constant > 0.0) ||
      !(params.max_current > 0.0) || params.encoder_counts < 4 || !(params.max_speed > 0.0) ||
      params.watchdog_cycles < 1 || !(params.thermal_time_constant > 0.0) ||
      !(params.quick_stop_ramp > 0.0) || params.velocity_filter_time < 0.0) {
    throw std::invalid_argument("Cia402Drive: impossible drive parameters (see drives.yaml)");
  }
  h_ = 1.0 / params.torque_loop_rate;
  lag_ = -std::expm1(-h_ / params.time_constant);
  vel_gain_ =
      params.velocity_filter_time > 0.0 ? -std::expm1(-h_ / params.velocity_filter_time) : 1.0;
  heat_gain_ = -std::expm1(-h_ / params.thermal_time_constant);
  limit_ = params.torque_limit();
  count_per_rad_ = static_cast<double>(params.encoder_counts) / (2.0 * std::numbers::pi);
  reset(0.0);
}

void Cia402Drive::reset(double motor_angle) {
  state_ = params_.boot_time > 0.0 ? State::kNotReadyToSwitchOn : State::kSwitchOnDisabled;
  timer_ = params_.boot_time;
  fault_ = Fault::kNone;
  mode_ = last_mode_request_ = cia402::kModeNone;
  mode_refused_ = false;
  last_fault_reset_bit_ = false;
  target_ = quick_stop_from_ = torque_ = 0.0;
  over_torque_for_ = mean_square_ = 0.0;
  limited_ = thermal_warning_ = false;
  refused_modes_ = limited_ticks_ = missed_ = 0;
  counts_ = std::llround(motor_angle * count_per_rad_);
  velocity_ = 0.0;
}

bool Cia402Drive::power_stage_on() const {
  return state_ == State::kOperationEnabled || state_ == State::kQuickStopActive;
}

void Cia402Drive::enter_fault(Fault f) {
  if (state_ == State::kFault || state_ == State::kFaultReactionActive) return;
  fault_ = f;
  torque_ = target_ = quick_stop_from_ = 0.0;  // the power stage is switched off at once
  over_torque_for_ = 0.0;
  if (params_.fault_reaction_time > 0.0) {
    state_ = State::kFaultReactionActive;  // transition 13
    timer_ = params_.fault_reaction_time;
  } else {
    state_ = State::kFault;  // 13 + 14
  }
}

void Cia402Drive::inject(Fault f) {
  if (f != Fault::kNone) enter_fault(f);
}

void Cia402Drive::command(const cia402::RxPdo& rx, bool fresh) {
  missed_ = fresh ? 0 : missed_ + 1;
  const bool watched = state_ == State::kReadyToSwitchOn || state_ == State::kSwitchedOn ||
                       state_ == State::kOperationEnabled || state_ == State::kQuickStopActive;
  if (watched && missed_ >= params_.watchdog_cycles) {
    enter_fault(Fault::kCommunication);
    return;
  }

  // Mode of operation 0x6060: CST is accepted, "no mode" (0) leaves the active mode, anything
  // else is refused: 0x6061 keeps the active mode and the statusword shows the warning bit.
  if (rx.mode == cia402::kModeCyclicSyncTorque) {
    mode_ = rx.mode;
    mode_refused_ = false;
  } else if (rx.mode != cia402::kModeNone) {
    if (rx.mode != last_mode_request_) ++refused_modes_;
    mode_refused_ = true;
  } else {
    mode_refused_ = false;
  }
  last_mode_request_ = rx.mode;
  target_ = std::isfinite(rx.target_torque) ? rx.target_torque : 0.0;

  const std::uint16_t cw = rx.controlword;
  const bool reset_bit = (cw & cia402::kCwFaultReset) != 0;
  const bool reset_edge = reset_bit && !last_fault_reset_bit_;
  last_fault_reset_bit_ = reset_bit;

  if (state_ == State::kFault) {
    if (reset_edge) {  // transition 15
      state_ = State::kSwitchOnDisabled;
      fault_ = Fault::kNone;
    }
    return;
  }
  if (state_ == State::kNotReadyToSwitchOn || state_ == State::kFaultReactionActive) return;
  if (reset_bit) return;  // with bit 7 set no device command is decoded

  const bool disable_voltage = (cw & 0x02) == 0x00;
  const bool quick_stop = (cw & 0x06) == 0x02;
  const bool shutdown = (cw & 0x07) == 0x06;
  const bool switch_on = (cw & 0x0F) == 0x07;  // also "disable operation"
  const bool enable_operation = (cw & 0x0F) == 0x0F;

  switch (state_) {
    case State::kSwitchOnDisabled:
      if (shutdown) state_ = State::kReadyToSwitchOn;  // 2
      break;
    case State::kReadyToSwitchOn:
      if (switch_on || enable_operation) {
        state_ = State::kSwitchedOn;  // 3 (enable operation continues with 4 next cycle)
      } else if (disable_voltage || quick_stop) {
        state_ = State::kSwitchOnDisabled;  // 7
      }
      break;
    case State::kSwitchedOn:
      if (enable_operation) {
        state_ = State::kOperationEnabled;  // 4
        torque_ = 0.0;
      } else if (shutdown) {
        state_ = State::kReadyToSwitchOn;  // 6
      } else if (disable_voltage || quick_stop) {
        state_ = State::kSwitchOnDisabled;  // 10
      }
      break;
    case State::kOperationEnabled:
      if (switch_on) {
        state_ = State::kSwitchedOn;  // 5
      } else if (shutdown) {
        state_ = State::kReadyToSwitchOn;  // 8
      } else if (disable_voltage) {
        state_ = State::kSwitchOnDisabled;  // 9
      } else if (quick_stop) {
        state_ = State::kQuickStopActive;  // 11
        quick_stop_from_ = std::clamp(torque_, -limit_, limit_);
      }
      break;
    case State::kQuickStopActive:
      if (disable_voltage) {
        state_ = State::kSwitchOnDisabled;  // 12
      } else if (enable_operation) {
        state_ = State::kOperationEnabled;  // 16
      }
      break;
    default:
      break;
  }
  if (!power_stage_on()) {
    torque_ = 0.0;
    over_torque_for_ = 0.0;
  }
}

double Cia402Drive::tick() {
  if (state_ == State::kNotReadyToSwitchOn || state_ == State::kFaultReactionActive) {
    timer_ -= h_;
    if (timer_ <= 0.0) {
      state_ = state_ == State::kNotReadyToSwitchOn ? State::kSwitchOnDisabled  // 1
                                                    : State::kFault;            // 14
    }
  }

  double demand = 0.0;
  limited_ = false;
  if (state_ == State::kOperationEnabled && mode_ == cia402::kModeCyclicSyncTorque) {
    if (std::abs(target_) > params_.peak_torque) {
      over_torque_for_ += h_;
      if (over_torque_for_ > params_.over_torque_time) {
        enter_fault(Fault::kOverTorque);
        return 0.0;
      }
    } else {
      over_torque_for_ = 0.0;
    }
    limited_ = std::abs(target_) > limit_;
    demand = std::clamp(target_, -limit_, limit_);
  } else if (state_ == State::kQuickStopActive) {
    // Quick stop in CST: the demand ramps to zero at quick_stop_ramp and stays there.
    const double step = params_.quick_stop_ramp * h_;
    quick_stop_from_ = quick_stop_from_ > 0.0 ? std::max(0.0, quick_stop_from_ - step)
                                              : std::min(0.0, quick_stop_from_ + step);
    demand = quick_stop_from_;
  }
  if (limited_) ++limited_ticks_;

  if (power_stage_on()) {
    torque_ += lag_ * (demand - torque_);  // exact discretisation of τ·ẏ + y = u over h
  } else {
    torque_ = 0.0;
  }
  mean_square_ += heat_gain_ * (torque_ * torque_ - mean_square_);
  thermal_warning_ = mean_square_ > params_.continuous_torque * params_.continuous_torque;
  return torque_;
}

void Cia402Drive::sample(double motor_angle) {
  const std::int64_t c = std::llround(motor_angle * count_per_rad_);
  const double raw = static_cast<double>(c - counts_) / (count_per_rad_ * h_);
  counts_ = c;
  velocity_ += vel_gain_ * (raw - velocity_);
  if (power_stage_on() && std::abs(velocity_) > params_.max_speed) enter_fault(Fault::kOverSpeed);
}

double Cia402Drive::rms_torque() const { return std::sqrt(mean_square_); }

cia402::TxPdo Cia402Drive::feedback() const {
  cia402::TxPdo tx;
  std::uint16_t sw = cia402::statusword_bits(state_) | cia402::kSwRemote;
  if (mode_refused_ || thermal_warning_) sw |= cia402::kSwWarning;
  if (limited_) sw |= cia402::kSwInternalLimit;
  if (state_ == State::kOperationEnabled &&
      std::abs(torque_ - std::clamp(target_, -limit_, limit_)) <= 0.01 * limit_) {
    sw |= cia402::kSwTargetReached;
  }
  tx.statusword = sw;
  tx.mode_display = mode_;
  tx.position = static_cast<std::int32_t>(static_cast<std::uint32_t>(counts_));  // modulo 2³²
  tx.velocity = velocity_;
  tx.torque = torque_;
  tx.error_code = error_code(fault_);
  return tx;
}

// ---------------------------------------------------------------------------------------------

namespace {

int whole_ratio(double a, double b, const char* what) {
  const double r = a / b;
  if (!(r >= 1.0) || std::abs(r - std::round(r)) > 1e-9) {
    throw std::invalid_argument(std::string("DriveSet: ") + what);
  }
  return static_cast<int>(std::lround(r));
}

}  // namespace

DriveSet::DriveSet(const DriveParams& p, double control_rate, double plant_rate)
    : drives_{Cia402Drive(p), Cia402Drive(p), Cia402Drive(p),
              Cia402Drive(p), Cia402Drive(p), Cia402Drive(p)},
      ticks_per_cycle_(
          whole_ratio(p.torque_loop_rate, control_rate,
                      "torque_loop_rate must be a whole multiple of the control rate")),
      steps_per_tick_(whole_ratio(plant_rate, p.torque_loop_rate,
                                  "the plant rate must be a whole multiple of torque_loop_rate")),
      torque_gain_(p.torque_gain) {
  for (int i = 0; i < cia402::kAxes; ++i) tx_[static_cast<std::size_t>(i)] = drives_[i].feedback();
}

void DriveSet::reset(const RobotPlant& plant) {
  const CableVector xi = plant.motor_angle();
  for (int i = 0; i < cia402::kAxes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    drives_[k].reset(xi[i]);
    rx_[k] = cia402::RxPdo{};
    tx_[k] = drives_[k].feedback();
  }
  fresh_ = false;
  torque_.setZero();
  cycles_ = 0;
}

void DriveSet::write(const cia402::RxArray& rx) {
  rx_ = rx;
  fresh_ = true;
}

void DriveSet::advance(RobotPlant& plant) {
  for (std::size_t k = 0; k < drives_.size(); ++k) drives_[k].command(rx_[k], fresh_);
  fresh_ = false;
  for (int t = 0; t < ticks_per_cycle_; ++t) {
    for (int i = 0; i < cia402::kAxes; ++i)
      torque_[i] = torque_gain_ * drives_[static_cast<std::size_t>(i)].tick();
    plant.advance(torque_, steps_per_tick_);
    const CableVector xi = plant.motor_angle();
    for (int i = 0; i < cia402::kAxes; ++i) drives_[static_cast<std::size_t>(i)].sample(xi[i]);
  }
  for (std::size_t k = 0; k < drives_.size(); ++k) tx_[k] = drives_[k].feedback();
  ++cycles_;
}

void DriveSet::inject(const FaultCommand& c) {
  if (c.axis < 0 || c.axis >= cia402::kAxes) return;
  drives_[static_cast<std::size_t>(c.axis)].inject(c.fault);
}

const Cia402Drive& DriveSet::drive(int axis) const {
  return drives_[static_cast<std::size_t>(std::clamp(axis, 0, cia402::kAxes - 1))];
}

}  // namespace dartcatch::sim
