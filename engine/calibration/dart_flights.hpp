#pragma once
// The flights of the dart step (dart_fit.hpp) as the engine sees them: camera frames through the
// engine's own tracking chain (runtime::TrackingStage: marker assignment, Sect. 6.3; EKF and
// throw detection, Sect. 6.4), never the simulator's labels.
//
// A flight is the reported track from its first airborne frame (the throw detection switched it
// to Eq. 6.21) up to the impact event, ending earlier where the front marker comes within
// `board_margin` of the configured board plane (the dart is about to stick; the cameras lose
// markers there). Only the markers the tracker assigned are kept; the EKF's state at the first
// frame is the fit's start.
//
// From a lab's throw logs (`flights_from_logs`) the frames are the logged tracker outputs; in
// simulation (`record_simulated_flights`) the darts are thrown at the board standing at home
// with its drives disabled and braked — what a lab does to record flights — by the world's
// player (runtime::SimWorld: the world's cameras, noise, ghosts and true dart). What the world
// knows (each throw's drawn constants) is returned separately, for the report only.
//
// Offline: allocates, not real-time safe.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/dart_fit.hpp"
#include "config/config.hpp"
#include "sim/world.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::calibration {

/// Cuts one flight out of the tracker's per-frame outputs.
class FlightCollector {
 public:
  /// `surface_z`: the configured board plane [m]; `board_margin` [m].
  FlightCollector(double surface_z, double board_margin);
  /// One frame's tracker output (in frame order).
  void add(const tracking::TrackerOutput& out);
  /// True once the flight has ended (impact event, the board margin, or the track was lost).
  [[nodiscard]] bool done() const { return done_; }
  /// The flight so far (times relative to its first airborne frame, where initial_state is).
  [[nodiscard]] const Flight& flight() const { return flight_; }

 private:
  double surface_z_, margin_;
  Flight flight_;
  int track_id_ = -1;
  std::int64_t t0_ns_ = 0;
  bool done_ = false;
};

/// What the simulated world knew about one recorded throw: for the report, never for the fit.
struct FlightTruth {
  std::uint64_t seed = 0;
  double C_f = 0.0, C_d = 0.0, C_l = 0.0;  ///< this throw's drawn constants
  bool impacted = false;
};

struct FlightRecordingOptions {
  int throws = 40;
  std::uint64_t seed = 1;  ///< throw i gets runtime::throw_seed(seed, i)
  std::string profile = "amateur";
  sim::World world;
  double board_margin = 0.02;  ///< [m]
  double timeout = 5.0;        ///< longest recording per throw [s]
};

struct RecordedFlights {
  std::vector<Flight> flights;     ///< one per throw, in throw order (may be short or empty)
  std::vector<FlightTruth> truth;  ///< the same order
};

/// The flights of the throw logs in `folder` (throw_*.h5, docs/log-format.md, in name order):
/// each file's frame rows as the tracker saw them when the throw was recorded (its assigned
/// markers and states, runtime::tracker_output), cut as FlightCollector cuts them. What a lab
/// has after a session of catches. `files` gets the file names. Throws io::LogError naming a
/// file that is not a throw log, std::runtime_error if `folder` holds none.
[[nodiscard]] std::vector<Flight> flights_from_logs(const std::filesystem::path& folder,
                                                    double surface_z, double board_margin,
                                                    std::vector<std::string>* files = nullptr);

/// Throws `options.throws` darts in the simulated world and records what the tracker saw.
/// Throws std::invalid_argument (unknown profile, …).
[[nodiscard]] RecordedFlights record_simulated_flights(const config::Config& config,
                                                       const FlightRecordingOptions& options);

}  // namespace dartcatch::calibration
