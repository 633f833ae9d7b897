#pragma once
// The parts of the front end's Snapshot (engine_api.hpp) that come from the catch core: the
// state machine and the control record, the tracking message and the dart's predicted path.
// The paced engine adds the simulation truth (hardware.hpp), the score (throw_score.hpp) and
// its health (engine_health.hpp). Real-time safe: nothing allocates.

#include "config/config.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/engine_api.hpp"

namespace dartcatch::runtime {

/// State, fault, target, set-points, pose, cable forces and torques, drive statuswords; the
/// truth fields as a robot has them (the measured pose, no frame displacement, no true dart).
void fill_control(const ControlRecord& rec, const ControlStage& control,
                  const config::Config& config, Snapshot& s);

/// The dart as the tracker has it and, while airborne, its predicted path.
void fill_tracking(const TrackingMessage& m, const model::DartModel& model, double surface_z,
                   Snapshot& s);

}  // namespace dartcatch::runtime
