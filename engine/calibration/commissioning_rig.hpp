#pragma once
// The robot as commissioning drives it: commanded positioning moves and standstills, the
// forward kinematics x̂ of every control cycle and every camera frame that arrived — what a lab
// records with the engine running. The engine's side is the configuration's: the CiA 402 master
// (runtime::DriveMaster), the motion chain of a catch (runtime::MotionChain: OTG → input shaper
// → PD+) and its forward kinematics. What it runs on is a RigLink:
//   - simulated: runtime::SimWorld, the world `simulate --world` runs, one cycle per call as
//     fast as it computes (make_simulated_link); nothing of the world's truth reaches the
//     recording;
//   - a robot: its drives over the UDP drive bus and its cameras over NatNet
//     (runtime::make_robot_hardware: dartcatch-sim, or Motive and a drive gateway), the cycle
//     paced by CLOCK_MONOTONIC at controller.yaml's rate (make_robot_link).
//
// A robot's drive bus can stall (a loaded machine): past the bus timeout (drives.yaml
// timeout_cycles) the controller would go on with stale encoders, past the drives' watchdog they
// fault with a communication error and hold on their brakes. The
// rig then does what an operator would — resets the fault, enables again from where the board
// stands, goes back to the start of the interrupted move and runs it again — at most
// `kMaxRecoveries` times per rig, each printed on stderr and counted (recoveries()). A drive fault
// of any other kind (excess torque, over-speed: error code 0x603F), a controller fault, or any
// fault of the simulated robot ends the step with the reason.
//
// The robot's cycles run only inside the rig's calls: between two calls on an enabled robot the
// caller must not spend longer than a few cycles — fits and the like wait until finish().
//
// Offline: allocates (the recording), not real-time safe. A robot's control cycle runs on the
// calling thread with the control thread's real-time request (realtime.yaml control); the
// recording grows by amortised doubling from a minute's worth, touched before the drives are on.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "calibration/frame_deviation.hpp"
#include "common/camera_frame.hpp"
#include "common/cia402.hpp"
#include "config/config.hpp"
#include "runtime/drive_master.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/motion_chain.hpp"
#include "sim/world.hpp"

namespace dartcatch::calibration {

/// What the engine received and computed while the rig ran (one clock: the engine's).
struct Recording {
  std::vector<PoseSample> fk;        ///< x̂ = FK(ξ) at every control cycle k·T_s
  std::vector<PoseSample> setpoint;  ///< the controller's set-point x_d of the same cycles
  std::vector<CameraFrame> frames;   ///< every camera frame, as it arrived
};

/// How a robot's control cycles kept their grid (runtime::PeriodicClock, kSkip).
struct RigTiming {
  std::int64_t cycles = 0;
  std::int64_t overruns = 0;    ///< cycles that ended after the next grid point
  std::int64_t skipped = 0;     ///< grid points without a cycle
  double longest_gap = 0.0;     ///< the longest time between two cycles' starts [s]
  double longest_gap_at = 0.0;  ///< the rig's time at the end of that gap [s]
  double recent_gap = 0.0;      ///< the longest in the last 1–2 s (what a fault followed) [s]
  double recent_gap_at = 0.0;   ///< … and the rig's time at its end [s]
};

/// The robot under the rig: its drives' process data and its camera frames on one clock.
class RigLink {
 public:
  virtual ~RigLink() = default;
  /// Starts a control cycle (a robot: at the cycle's deadline) and returns the drives' newest
  /// feedback. `link_ok` = the drives answered within the bus timeout.
  [[nodiscard]] virtual const cia402::TxArray& begin_cycle(bool& link_ok) = 0;
  /// Ends the cycle with the drives' commands (the simulated world advances one cycle).
  virtual void end_cycle(const cia402::RxArray& rx) = 0;
  /// The next camera frame that arrived (engine clock); false if none.
  [[nodiscard]] virtual bool next_frame(CameraFrame& out) = 0;
  /// Engine time of the cycle about to run [s].
  [[nodiscard]] virtual double time() const = 0;
  /// A robot (real time, recoverable bus stalls) rather than the lockstep simulation.
  [[nodiscard]] virtual bool robot() const = 0;
  /// "simulated world typical_lab" / "drives 127.0.0.1:4000, cameras 127.0.0.1:1510 (unicast)".
  [[nodiscard]] virtual std::string describe() const = 0;
  /// A robot's cycle timing so far (cycles, overruns, grid points skipped, the longest time
  /// between two cycles); zeros in simulation.
  [[nodiscard]] virtual RigTiming timing() const { return {}; }
};

/// The simulated robot: runtime::SimWorld (elastic plant, thrower "amateur" idle) on `world`
/// with `seed`. Throws std::invalid_argument on a bad configuration or world.
[[nodiscard]] std::unique_ptr<RigLink> make_simulated_link(const config::Config& config,
                                                           const sim::World& world,
                                                           std::uint64_t seed);
/// A robot over its sockets (RobotEngineOptions: camera server, multicast group, drive peer;
/// "" = natnet.yaml and drives.yaml), the handshake done. Throws std::invalid_argument (a bad
/// endpoint) or std::runtime_error (a socket, no camera server answering).
[[nodiscard]] std::unique_ptr<RigLink> make_robot_link(const config::Config& config,
                                                       const runtime::RobotEngineOptions& options);

class CommissioningRig {
 public:
  /// Robot faults of a communication stall the rig recovers from (see the header comment).
  static constexpr int kMaxRecoveries = 10;

  /// The robot at rest, drives disabled (brakes on), homed as the engine homes: at runtime.yaml's
  /// home (the encoders read there), or with runtime.yaml homing.motor_angles wherever the
  /// board stands. Throws std::runtime_error if a robot's drives do not answer.
  CommissioningRig(const config::Config& config, std::unique_ptr<RigLink> link);
  /// Over the simulated `world` (make_simulated_link).
  CommissioningRig(const config::Config& config, const sim::World& world, std::uint64_t seed);
  ~CommissioningRig();
  CommissioningRig(const CommissioningRig&) = delete;
  CommissioningRig& operator=(const CommissioningRig&) = delete;

  /// Enables the drives (a fault they hold from before — a master that left — is reset first)
  /// and holds home for `settle` seconds. Throws std::runtime_error if the drives do not come up
  /// within two seconds or the controller faults.
  void enable(double settle = 0.5);
  /// Moves to `target` [m, m, rad] through the trajectory generator (and the input shaper if
  /// `shaped`) and holds it `hold` seconds after the set-point came to rest. Returns the time the
  /// set-point came to rest [s]. Throws std::runtime_error if the controller or a drive faults
  /// (beyond the recoveries of a robot's bus stalls).
  double move_to(const Pose& target, bool shaped, double hold);
  /// Holds the current set-point for `seconds`.
  void hold(double seconds);
  /// Disables the drives (brakes on) and waits until they report it.
  void disable();
  /// The recording is complete. A robot goes back to runtime.yaml's home (a shaped move, a
  /// short hold) and is disabled there — where the next master (the next step, the engine)
  /// homes; the simulation just stops. Call it before computing on the recording: a robot's
  /// drives stop on their watchdog when the cycles pause for longer than it (10 ms).
  void finish();

  [[nodiscard]] const Recording& recording() const { return rec_; }
  /// Forgets what was recorded so far (the rig keeps running; the memory is kept).
  void clear_recording();
  [[nodiscard]] double time() const { return link_->time(); }
  [[nodiscard]] double camera_rate() const { return camera_rate_; }
  [[nodiscard]] const RigLink& link() const { return *link_; }
  /// Bus stalls recovered from so far.
  [[nodiscard]] int recoveries() const { return recoveries_; }
  /// What the encoders read with the board at home [rad]: runtime.yaml homing.motor_angles, or
  /// without them the reading at the start (the board stood at home). A robot's steps record it,
  /// so that every later master homes where this one did, wherever the board stands.
  [[nodiscard]] const CableVector& home_reference() const { return home_reference_; }

 private:
  /// Why a cycle could not go on.
  enum class Trouble { kNone, kDriveFault, kController };
  /// One control cycle towards `target`.
  Trouble cycle(const Pose& target, bool shaped, bool enable);
  /// Throws (simulation, a controller fault, recoveries used up) or recovers from a robot's
  /// drive fault: reset, enable where the board stands.
  void recover_or_throw(Trouble t);
  [[nodiscard]] std::string fault_text() const;

  std::unique_ptr<RigLink> link_;
  runtime::DriveMaster master_;
  runtime::MotionChain chain_;
  control::ControllerOutput out_;
  Pose home_;
  Pose target_;
  CableVector home_reference_ = CableVector::Zero();
  double camera_rate_;
  double dt_;
  bool link_ok_ = true;
  std::uint16_t error_code_ = 0;  ///< 0x603F of the first faulted drive
  int recoveries_ = 0;
  CameraFrame frame_;
  Recording rec_;
};

}  // namespace dartcatch::calibration
