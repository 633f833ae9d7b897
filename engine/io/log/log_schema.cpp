#include "io/log/log_schema.hpp"

#include <array>
#include <cstddef>

#include "io/log/throw_log.hpp"

namespace dartcatch::io::log_schema {
namespace {

using T = ColumnType;

// A field of sample type S: name = member name, its type, its shape.
#define DC_COL(S, member, type, d1, d2, unit, desc) \
  Column { #member, type, offsetof(S, member), d1, d2, unit, desc }
#define DC_COL_OPTIONAL(S, member, type, d1, d2, unit, desc) \
  Column { #member, type, offsetof(S, member), d1, d2, unit, desc, true }

constexpr int kM = kMaxFrameMarkers;
constexpr int kD = model::kDartStateDim;

const std::array kCycleColumns = {
    DC_COL(CycleSample, time, T::kF64, 0, 0, "s", "engine time k·T_s"),
    DC_COL(CycleSample, target, T::kF64, 3, 0, "m, m, rad", "x_set: board set-point from tracking"),
    DC_COL(CycleSample, otg_pose, T::kF64, 3, 0, "m, m, rad", "OTG output (before the shaper)"),
    DC_COL(CycleSample, otg_vel, T::kF64, 3, 0, "m/s, m/s, rad/s", "OTG velocity"),
    DC_COL(CycleSample, otg_acc, T::kF64, 3, 0, "m/s², m/s², rad/s²", "OTG acceleration"),
    DC_COL(CycleSample, shaped_pose, T::kF64, 3, 0, "m, m, rad", "x_d after the input shaper"),
    DC_COL(CycleSample, shaped_vel, T::kF64, 3, 0, "m/s, m/s, rad/s", "shaped velocity"),
    DC_COL(CycleSample, shaped_acc, T::kF64, 3, 0, "m/s², m/s², rad/s²", "shaped acceleration"),
    DC_COL(CycleSample, measured_pose, T::kF64, 3, 0, "m, m, rad", "x̂ (forward kinematics)"),
    DC_COL(CycleSample, true_pose, T::kF64, 3, 0, "m, m, rad", "simulation: true pose"),
    DC_COL(CycleSample, frame_displacement, T::kF64, 0, 0, "m", "simulation: frame displacement"),
    DC_COL(CycleSample, force_setpoint, T::kF64, 6, 0, "N", "τ* commanded cable forces"),
    DC_COL(CycleSample, motor_torque, T::kF64, 6, 0, "N·m", "T_d motor torques"),
    DC_COL(CycleSample, plant_force, T::kF64, 6, 0, "N", "simulation: plant cable forces"),
    DC_COL(CycleSample, statusword, T::kU16, 6, 0, "bits", "CiA 402 statusword per drive"),
    DC_COL(CycleSample, control_mode, T::kU8, 0, 0, "enum control::ControlMode", "controller mode"),
    DC_COL(CycleSample, control_status, T::kU8, 0, 0, "enum control::ControlStatus",
           "controller status"),
    DC_COL(CycleSample, safety_reason, T::kU8, 0, 0, "enum control::SafetyReason",
           "controller safety reason"),
    DC_COL(CycleSample, otg_status, T::kU8, 0, 0, "enum motion::OtgStatus", "OTG status"),
    DC_COL(CycleSample, catch_state, T::kU8, 0, 0, "enum runtime::CatchState", "catch state"),
    DC_COL(CycleSample, has_truth, T::kU8, 0, 0, "bool", "simulation truth fields valid"),
};

const std::array kFrameColumns = {
    DC_COL(FrameSample, time, T::kF64, 0, 0, "s", "capture time t_j, engine clock"),
    DC_COL(FrameSample, frame_number, T::kI64, 0, 0, "1", "source frame counter"),
    DC_COL(FrameSample, capture_time_ns, T::kI64, 0, 0, "ns", "mid-exposure time"),
    DC_COL(FrameSample, arrival_time_ns, T::kI64, 0, 0, "ns", "arrival at the engine"),
    DC_COL(FrameSample, marker_count, T::kI32, 0, 0, "1", "raw markers in use"),
    DC_COL(FrameSample, marker_position, T::kF64, kM, 3, "m", "raw markers, robot frame"),
    DC_COL(FrameSample, marker_size, T::kF64, kM, 0, "m", "raw marker diameter"),
    DC_COL(FrameSample, marker_residual, T::kF64, kM, 0, "m", "raw marker residual"),
    DC_COL(FrameSample, marker_id, T::kI32, kM, 0, "1", "raw marker id of the source"),
    DC_COL(FrameSample, marker_flags, T::kU32, kM, 0, "bits RawMarkerFlag",
           "what the source filled in"),
    DC_COL(FrameSample, events, T::kU32, 0, 0, "bits tracking::TrackerEvent", "tracker events"),
    DC_COL(FrameSample, active_tracks, T::kI32, 0, 0, "1", "tracks followed"),
    DC_COL(FrameSample, track_id, T::kI32, 0, 0, "1", "id of the reported track (-1: none)"),
    DC_COL(FrameSample, assigned_position, T::kF64, 3, 3, "m", "assigned markers F, M, B"),
    DC_COL(FrameSample, assigned_residual, T::kF64, 3, 0, "m", "residual of F, M, B"),
    DC_COL(FrameSample, assigned_index, T::kI32, 3, 0, "1", "index of F, M, B in the frame"),
    DC_COL(FrameSample, assignment_cost, T::kF64, 0, 0, "m or m²", "assignment cost"),
    DC_COL(FrameSample, assignment_status, T::kU8, 0, 0, "enum tracking::AssignmentStatus",
           "marker assignment"),
    DC_COL(FrameSample, observer_status, T::kU8, 0, 0, "enum tracking::ObserverStatus", "EKF"),
    DC_COL(FrameSample, stage, T::kU8, 0, 0, "enum model::FlightStage", "flight stage u"),
    DC_COL(FrameSample, throw_state, T::kU8, 0, 0, "enum tracking::ThrowState", "detector"),
    DC_COL(FrameSample, state, T::kF64, kD, 0, "SI", "EKF state ẑ⁺ (Eq. 6.8)"),
    DC_COL(FrameSample, covariance, T::kF64, kD, kD, "SI²", "EKF covariance P⁺"),
    DC_COL(FrameSample, impact_status, T::kU8, 0, 0, "enum tracking::ImpactStatus",
           "impact prediction"),
    DC_COL(FrameSample, impact_valid, T::kU8, 0, 0, "bool", "prediction valid"),
    DC_COL(FrameSample, impact_point, T::kF64, 2, 0, "m", "predicted impact (x̂_p, ŷ_p)"),
    DC_COL(FrameSample, time_to_impact, T::kF64, 0, 0, "s", "t̂_p − t_j"),
    DC_COL(FrameSample, impact_state, T::kF64, kD, 0, "SI", "predicted state at impact"),
    DC_COL(FrameSample, flight_time_estimate, T::kF64, 0, 0, "s", "T̂_tot (Eq. 6.47)"),
    DC_COL(FrameSample, impact_steps, T::kI32, 0, 0, "1", "Heun steps n_p"),
    DC_COL(FrameSample, plan_status, T::kU8, 0, 0, "enum tracking::PlanStatus", "planner"),
    DC_COL(FrameSample, plan_clipped, T::kU8, 0, 0, "bool", "plan clipped"),
    DC_COL(FrameSample, set_point_valid, T::kU8, 0, 0, "bool", "set-point valid"),
    DC_COL(FrameSample, set_point, T::kF64, 3, 0, "m, m, rad", "x_set (Eq. 6.49–6.50)"),
    DC_COL(FrameSample, phi_p, T::kF64, 0, 0, "rad", "accepted polar angle of the impact"),
    DC_COL(FrameSample, board_status, T::kU8, 0, 0, "enum tracking::BoardPoseStatus",
           "board seen by the cameras"),
    DC_COL(FrameSample, board_markers, T::kI32, 0, 0, "1", "board markers fitted"),
    DC_COL(FrameSample, board_pose, T::kF64, 3, 0, "m, m, rad", "seen board pose, cameras' frame"),
    DC_COL(FrameSample, board_face_z, T::kF64, 0, 0, "m", "seen face plane at the bull"),
    DC_COL(FrameSample, board_normal, T::kF64, 3, 0, "1", "seen face normal"),
    DC_COL(FrameSample, board_rms, T::kF64, 0, 0, "m", "board fit residual RMS"),
    DC_COL_OPTIONAL(FrameSample, board_prior, T::kF64, 3, 0, "m, m, rad",
                    "where the board was expected without a recent fit (set-point)"),
    DC_COL_OPTIONAL(FrameSample, wait_phi, T::kF64, 0, 0, "rad",
                    "the rotation the board waited at (a turn's)"),
    DC_COL(FrameSample, has_truth, T::kU8, 0, 0, "bool", "simulation truth valid"),
    DC_COL(FrameSample, true_phase, T::kU8, 0, 0, "enum (simulator dart phase)", "true phase"),
    DC_COL(FrameSample, true_state, T::kF64, kD, 0, "SI", "simulation: true dart state z"),
};

const std::array kEventColumns = {
    DC_COL(EventSample, time, T::kF64, 0, 0, "s", "engine time"),
    DC_COL(EventSample, kind, T::kU8, 0, 0, "enum io::EventKind", "what happened"),
    DC_COL(EventSample, text, T::kChar, kEventTextSize, 0, "text", "details (NUL-terminated)"),
};

#undef DC_COL

}  // namespace

std::size_t element_size(ColumnType t) {
  switch (t) {
    case T::kF64:
    case T::kI64:
      return 8;
    case T::kI32:
    case T::kU32:
      return 4;
    case T::kU16:
      return 2;
    case T::kU8:
    case T::kChar:
      return 1;
  }
  return 1;
}

int elements(const Column& c) {
  if (c.type == T::kChar) return 1;
  return (c.dim1 > 0 ? c.dim1 : 1) * (c.dim2 > 0 ? c.dim2 : 1);
}

std::size_t row_bytes(const Column& c) {
  if (c.type == T::kChar) return static_cast<std::size_t>(c.dim1);
  return element_size(c.type) * static_cast<std::size_t>(elements(c));
}

std::span<const Column> cycle_columns() { return kCycleColumns; }
std::span<const Column> frame_columns() { return kFrameColumns; }
std::span<const Column> event_columns() { return kEventColumns; }

}  // namespace dartcatch::io::log_schema
