#include "calibration/dart_flights.hpp"

#include <algorithm>
#include <stdexcept>

#include "io/log/throw_log.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/log_samples.hpp"
#include "runtime/monte_carlo.hpp"
#include "runtime/sim_world.hpp"

namespace dartcatch::calibration {

FlightCollector::FlightCollector(double surface_z, double board_margin)
    : surface_z_(surface_z), margin_(board_margin) {}

void FlightCollector::add(const tracking::TrackerOutput& out) {
  if (done_) return;
  const bool airborne = tracking::status_of(out) == tracking::TrackerStatus::kAirborne;
  if (track_id_ < 0) {
    if (!airborne) return;
    track_id_ = out.track_id;
    t0_ns_ = out.capture_time_ns;
    flight_.initial_state = out.state;
  } else if (!airborne || out.track_id != track_id_) {
    done_ = true;  // the track was lost or restarted: the flight ends with its last frame
    return;
  }
  if (out.has(tracking::kEventImpact)) {
    done_ = true;
    return;
  }
  MarkerFrame f;
  f.time = 1e-9 * static_cast<double>(out.capture_time_ns - t0_ns_);
  for (std::size_t s = 0; s < 3; ++s) {
    f.present[s] = out.markers.present(static_cast<int>(s));
    f.position[s] = out.markers.position[s];
  }
  if (f.present[0] && f.position[0].z() < surface_z_ + margin_) {
    done_ = true;  // about to stick: markers merge with the board, the dart decelerates
    return;
  }
  if (f.count() > 0) flight_.frames.push_back(f);
}

std::vector<Flight> flights_from_logs(const std::filesystem::path& folder, double surface_z,
                                      double board_margin, std::vector<std::string>* files) {
  std::vector<std::filesystem::path> paths;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("throw_", 0) == 0 && e.path().extension() == ".h5") paths.push_back(e.path());
  }
  if (ec) throw std::runtime_error(folder.string() + ": " + ec.message());
  if (paths.empty()) throw std::runtime_error(folder.string() + ": no throw logs (throw_*.h5)");
  std::sort(paths.begin(), paths.end());
  std::vector<Flight> flights;
  for (const std::filesystem::path& p : paths) {
    const io::ThrowLog log = io::read_throw_log(p);
    FlightCollector collector(surface_z, board_margin);
    for (const io::FrameSample& f : log.frames) {
      collector.add(runtime::tracker_output(f));
      if (collector.done()) break;
    }
    flights.push_back(collector.flight());
    if (files != nullptr) files->push_back(p.filename().string());
  }
  return flights;
}

RecordedFlights record_simulated_flights(const config::Config& config,
                                         const FlightRecordingOptions& o) {
  // The board stands at home, drives disabled (braked); the rigid plant holds it exactly.
  runtime::SimWorld world(config, sim::PlantKind::kRigid, o.profile, o.seed, o.world);
  runtime::TrackingStage tracking(config);
  const runtime::TrackingRequest request{};
  RecordedFlights rec;
  for (int i = 0; i < o.throws; ++i) {
    const std::uint64_t seed = runtime::throw_seed(o.seed, i);
    world.reset(config.runtime.home, seed);
    tracking.reset();
    world.start_throw(seed, 0.02, request.target);
    FlightCollector collector(config.board.surface_z, o.board_margin);
    while (world.time() < o.timeout && !collector.done()) {
      world.advance_without_data();
      while (const CameraFrame* frame = world.next_arrived_frame()) {
        (void)tracking.process(*frame, request);
        collector.add(tracking.output());
      }
      const sim::ThrowPhase phase = world.thrower().phase();
      if (phase == sim::ThrowPhase::kStuck || phase == sim::ThrowPhase::kMissedBoard) {
        // The recording of this throw ends a little after the dart stopped (the lab's
        // operator stops it); the collector has cut the flight by then.
        if (world.time() > world.thrower().outcome().impact_time + 0.05) break;
      }
    }
    rec.flights.push_back(collector.flight());
    const sim::ThrowDraw& d = world.thrower().draw();
    rec.truth.push_back({seed, d.C_f, d.C_d, d.C_l, world.thrower().outcome().impacted});
  }
  return rec;
}

}  // namespace dartcatch::calibration
