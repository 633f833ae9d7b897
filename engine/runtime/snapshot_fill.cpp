#include "runtime/snapshot_fill.hpp"

#include <cstdio>

namespace dartcatch::runtime {

void fill_control(const ControlRecord& rec, const ControlStage& control,
                  const config::Config& config, Snapshot& s) {
  const CatchSupervisor& sup = control.supervisor();
  s.time = rec.time;
  s.state = rec.state;
  s.fault = sup.fault();
  s.controller_reason = static_cast<std::uint8_t>(control.controller().fault());
  std::snprintf(s.reason.data(), s.reason.size(), "%s", sup.reason());
  s.stop_phase = rec.state == CatchState::kFault ? sup.stop_phase() : StopPhase::kNone;
  s.target_set = sup.target_set();
  s.target = sup.target();
  s.home = control.home();
  s.board_setpoint = rec.target;
  s.board_otg_setpoint = rec.otg.position;
  s.board_shaped_setpoint = rec.shaped.position;
  s.board_pose = rec.control.pose;
  s.board_true = rec.control.pose;
  s.has_truth = false;
  s.cable_force = rec.control.cable_force;
  s.plant_force = rec.control.cable_force;
  s.motor_torque = rec.control.torque;
  s.force_min = config.controller.forces.tau_min;
  s.force_max = config.controller.forces.tau_max;
  s.frame_displacement = 0.0;
  s.true_dart_visible = false;
  for (int i = 0; i < cia402::kAxes; ++i) {
    s.statusword[static_cast<std::size_t>(i)] = control.drives().statusword(i);
  }
}

void fill_tracking(const TrackingMessage& m, const model::DartModel& model, double surface_z,
                   Snapshot& s) {
  s.dart_tracked = m.status != tracking::TrackerStatus::kNoDart;
  s.dart_airborne = m.dart_airborne;
  s.dart_markers = m.dart_markers;
  s.impact_valid = m.impact_valid && m.dart_airborne;
  s.predicted_impact = m.predicted_impact;
  s.predicted_time_to_impact = m.time_to_impact;
  s.stuck_darts = m.stuck_darts;
  s.stuck = m.stuck;
  s.target_blocked = m.target_blocked;
  s.path_count = 0;
  if (s.dart_tracked && m.dart_airborne) fill_predicted_path(model, m.state, surface_z, s);
}

void fill_predicted_path(const model::DartModel& model, const model::DartState& z0,
                         double surface_z, Snapshot& s) {
  model::DartState z = z0;
  s.path_count = 0;
  for (int i = 0; i < kSnapshotPathPoints; ++i) {
    s.predicted_path[static_cast<std::size_t>(i)] = z.head<3>();
    s.path_count = i + 1;
    if (z.z() < surface_z) break;
    z += 0.01 * model.derivative(z, model::FlightStage::kAirborne);
  }
}

}  // namespace dartcatch::runtime
