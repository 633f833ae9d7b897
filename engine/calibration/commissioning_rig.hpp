#pragma once
// The robot as commissioning drives it: commanded positioning moves and standstills, the
// forward kinematics x̂ of every control cycle and every camera frame that arrived — what a lab
// records with the engine running. In simulation the robot is runtime::SimWorld (the world's
// plant, drives and cameras: the very world `simulate --world` runs); the engine's side is the
// configuration's: the CiA 402 master (runtime::DriveMaster), the motion chain of a catch
// (runtime::MotionChain: OTG → input shaper → PD+) and its forward kinematics. Nothing of the
// world's truth reaches the recording.
//
// Offline: allocates (the recording), not real-time safe.

#include <cstdint>
#include <vector>

#include "calibration/frame_deviation.hpp"
#include "common/camera_frame.hpp"
#include "config/config.hpp"
#include "runtime/drive_master.hpp"
#include "runtime/motion_chain.hpp"
#include "runtime/sim_world.hpp"
#include "sim/world.hpp"

namespace dartcatch::calibration {

/// What the engine received and computed while the rig ran (one clock: the engine's).
struct Recording {
  std::vector<PoseSample> fk;        ///< x̂ = FK(ξ) at every control cycle k·T_s
  std::vector<PoseSample> setpoint;  ///< the controller's set-point x_d of the same cycles
  std::vector<CameraFrame> frames;   ///< every camera frame, as it arrived
};

class CommissioningRig {
 public:
  /// The robot at rest at runtime.yaml's home, drives disabled (brakes on). Throws
  /// std::invalid_argument on a bad configuration or world.
  CommissioningRig(const config::Config& config, const sim::World& world, std::uint64_t seed);

  /// Enables the drives and holds home for `settle` seconds. Throws std::runtime_error if the
  /// drives do not come up within two seconds or the controller faults.
  void enable(double settle = 0.5);
  /// Moves to `target` [m, m, rad] through the trajectory generator (and the input shaper if
  /// `shaped`) and holds it `hold` seconds after the set-point came to rest. Returns the time the
  /// set-point came to rest [s]. Throws std::runtime_error if the controller faults.
  double move_to(const Pose& target, bool shaped, double hold);
  /// Holds the current set-point for `seconds`.
  void hold(double seconds);

  [[nodiscard]] const Recording& recording() const { return rec_; }
  /// Forgets what was recorded so far (the rig keeps running).
  void clear_recording() { rec_ = {}; }
  [[nodiscard]] double time() const { return world_.time(); }
  [[nodiscard]] double camera_rate() const { return camera_rate_; }
  /// The simulated robot (its truth is for reports and tests only).
  [[nodiscard]] const runtime::SimWorld& world() const { return world_; }

 private:
  /// One control cycle towards `target`.
  void cycle(const Pose& target, bool shaped, bool enable);

  runtime::SimWorld world_;
  runtime::DriveMaster master_;
  runtime::MotionChain chain_;
  control::ControllerOutput out_;
  Pose target_;
  double camera_rate_;
  Recording rec_;
};

}  // namespace dartcatch::calibration
