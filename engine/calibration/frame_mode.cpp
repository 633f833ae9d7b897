#include "calibration/frame_mode.hpp"

#include "calibration/board_sighting.hpp"
#include "calibration/frame_deviation.hpp"

namespace dartcatch::calibration {

Recording record_frame_test_move(CommissioningRig& rig, const config::Config& config,
                                 const FrameModeOptions& o, double& rest_time) {
  rig.enable();
  rest_time = rig.move_to(config.runtime.home + o.excursion, false, o.settle + o.duration + 0.1);
  rig.finish();
  return rig.recording();
}

FrameModeResult identify_frame_mode(const config::Config& config, const Recording& rec,
                                    double rest_time, const FrameModeOptions& o) {
  FrameModeResult r;
  r.rate = config.camera.rate;
  r.record_start = rest_time + o.settle;
  const double end = r.record_start + o.duration;
  // The board over the record (and a little before, so that the interpolation covers its start).
  const BoardSightings seen =
      sight_board(config, rec, r.record_start - 0.05, end + 0.05, config.camera.registration);
  r.frames = seen.frames;
  r.board_fits = static_cast<int>(seen.valid.size());
  r.message = board_visibility_problem(seen, o.min_seen);
  if (!r.message.empty()) return r;
  std::vector<PoseSample> measured;
  measured.reserve(seen.valid.size());
  for (const BoardSighting& s : seen.valid) measured.push_back({s.time, s.pose.planar});
  DeviationSeries d = deviation_series(measured, rec.fk, r.record_start, r.rate, o.max_gap);
  if (d.x.empty()) {
    r.message = d.message;
    return r;
  }
  const std::size_t n = static_cast<std::size_t>(o.duration * r.rate);
  if (d.x.size() > n) d.x.resize(n);
  r.deviation = d.x;
  r.fit = fit_damped_oscillation(r.deviation, r.rate, o.fit);
  r.ok = r.fit.status == OscillationStatus::kOk;
  if (!r.ok) r.message = r.fit.message;
  return r;
}

}  // namespace dartcatch::calibration
