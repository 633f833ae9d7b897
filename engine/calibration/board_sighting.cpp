#include "calibration/board_sighting.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace dartcatch::calibration {

BoardSightings sight_board(const config::Config& config, const Recording& rec, double from,
                           double to, const CameraRegistration& registration) {
  BoardSightings out;
  out.layout = config.board.marker_count;
  tracking::BoardPoseEstimator estimator(config.observer.board, config.board);
  std::size_t k = 0;  // the control cycle the frame arrived in (its set-point is the prior)
  CameraFrame f;
  for (const CameraFrame& reported : rec.frames) {
    f = reported;
    registration.to_robot(f);
    const double arrival = 1e-9 * static_cast<double>(f.arrival_time_ns);
    while (k + 1 < rec.setpoint.size() && rec.setpoint[k + 1].time <= arrival) ++k;
    // The rig commands end-effector poses; the board sits on them as board.yaml mounts it.
    const Pose prior =
        model::mounted_board_pose(rec.setpoint.empty() ? config.runtime.home : rec.setpoint[k].pose,
                                  config.board.mount_offset, config.board.mount_angle);
    const tracking::BoardPose& p = estimator.step(f, prior);
    const double t = f.capture_time();
    if (t < from || t > to) continue;
    ++out.frames;
    if (!p.valid()) continue;
    BoardSighting s;
    s.time = t;
    s.pose = p;
    // Which layout marker each claimed frame marker is: the one whose fitted position it is
    // nearest to (the fit kept it within the estimator's outlier distance).
    for (int m = 0; m < f.count; ++m) {
      if (!p.claimed.test(static_cast<std::size_t>(m))) continue;
      const Vec3& r = f.markers[static_cast<std::size_t>(m)].position;
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int i = 0; i < out.layout; ++i) {
        const Vec2& b = config.board.markers[static_cast<std::size_t>(i)];
        const double d = (p.rotation * Vec3(b.x(), b.y(), 0.0) + p.translation - r).norm();
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
      if (best < 0 || s.used.test(static_cast<std::size_t>(best))) continue;
      s.used.set(static_cast<std::size_t>(best));
      s.marker[static_cast<std::size_t>(best)] = r;
      ++out.used_count[static_cast<std::size_t>(best)];
    }
    out.valid.push_back(s);
  }
  return out;
}

std::string board_visibility_problem(const BoardSightings& s, double min_fraction) {
  std::ostringstream os;
  if (s.layout == 0) return "board.yaml lists no board markers: the cameras cannot see the board";
  if (s.frames == 0) return "no camera frames were recorded";
  const double fitted = static_cast<double>(s.valid.size()) / s.frames;
  if (fitted < min_fraction) {
    os.precision(3);
    os << "the board was seen in " << 100.0 * fitted << " % of " << s.frames << " frames (at least "
       << 100.0 * min_fraction << " % needed): its markers are hidden "
       << "or not where board.yaml puts them";
    return os.str();
  }
  for (int i = 0; i < s.layout; ++i) {
    const double seen =
        static_cast<double>(s.used_count[static_cast<std::size_t>(i)]) / s.valid.size();
    if (seen < min_fraction) {
      os.precision(3);
      os << "board marker " << i << " (board.yaml markers[" << i << "]) is missing: seen in "
         << 100.0 * seen << " % of " << s.valid.size() << " board fits (at least "
         << 100.0 * min_fraction << " % needed)";
      return os.str();
    }
  }
  return {};
}

}  // namespace dartcatch::calibration
