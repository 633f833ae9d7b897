#include "tracking/stuck_darts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dartcatch::tracking {

namespace {
constexpr int kMaxSightings = 200;  ///< the running mean's weight stops growing here
}  // namespace

StuckDartParams parse_stuck_dart_params(const ConfigNode& node) {
  StuckDartParams p;
  p.gate = node.number("gate", 1e-4, 0.05, "m");
  p.face_distance = node.number("face_distance", 0.0, 0.2, "m");
  p.max_speed = node.number("max_speed", 0.0, 1.0, "m/s");
  p.settle_time = node.number("settle_time", 0.0, 10.0, "s");
  p.lost_time = node.number("lost_time", 0.01, 10.0, "s");
  node.reject_unknown_keys();
  return p;
}

BoardFrame board_frame(const Pose& planar, double face_z) {
  BoardFrame b;
  const double c = std::cos(planar.z()), s = std::sin(planar.z());
  b.rotation << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  b.translation = Vec3(planar.x(), planar.y(), face_z);
  return b;
}

StuckDarts::StuckDarts(const StuckDartParams& params, const model::DartParams& dart)
    : params_(params), model_(dart) {}

void StuckDarts::update_pose(StuckDart& d) const {
  const Vec3 fb = d.markers[2] - d.markers[0];
  const double n = fb.norm();
  d.pose.axis = n > 1e-9 ? Vec3(fb / n) : Vec3::UnitZ();
  const model::DartParams& p = model_.params();
  // Eq. 6.10: F = r_D − l_D e; Eq. 6.40: T = r_D − l_T e.
  d.pose.tip = d.markers[0] + (p.l_D - p.l_T) * d.pose.axis;
}

void StuckDarts::claim(const CameraFrame& frame, const BoardFrame& board, double t,
                       std::bitset<kMaxFrameMarkers>& claimed) {
  const double gate2 = params_.gate * params_.gate;
  for (int i = 0; i < count_; ++i) {
    StuckDart& d = darts_[static_cast<std::size_t>(i)];
    bool seen = false;
    for (std::size_t m = 0; m < 3; ++m) {
      const Vec3 expected = board.to_camera(d.markers[m]);
      int best = -1;
      double best_d2 = gate2;
      for (int k = 0; k < frame.count; ++k) {
        if (claimed.test(static_cast<std::size_t>(k))) continue;
        const Vec3& p = frame.markers[static_cast<std::size_t>(k)].position;
        if (!p.allFinite()) continue;
        const double d2 = (p - expected).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = k;
        }
      }
      if (best < 0) continue;
      claimed.set(static_cast<std::size_t>(best));
      seen = true;
      const double w = 1.0 / static_cast<double>(d.sightings + 1);
      d.markers[m] += w * (board.to_board(frame.markers[static_cast<std::size_t>(best)].position) -
                           d.markers[m]);
    }
    if (seen) {
      d.last_seen = t;
      if (d.sightings < kMaxSightings) ++d.sightings;
      update_pose(d);
    }
  }
  // Pulled darts: none of their markers seen for lost_time.
  int kept = 0;
  for (int i = 0; i < count_; ++i) {
    const StuckDart& d = darts_[static_cast<std::size_t>(i)];
    if (t - d.last_seen <= params_.lost_time) darts_[static_cast<std::size_t>(kept++)] = d;
  }
  count_ = kept;
}

void StuckDarts::restore(const std::array<StuckDart, kMaxStuckDarts>& darts, int count) {
  count_ = std::clamp(count, 0, kMaxStuckDarts);
  for (int i = 0; i < count_; ++i) {
    StuckDart& d = darts_[static_cast<std::size_t>(i)];
    d = darts[static_cast<std::size_t>(i)];
    update_pose(d);
  }
}

bool StuckDarts::add(const model::DartState& z, const BoardFrame& board, double t) {
  if (count_ >= kMaxStuckDarts) return false;
  StuckDart& d = darts_[static_cast<std::size_t>(count_++)];
  const model::MarkerVector y = model_.markers(z);
  for (std::size_t m = 0; m < 3; ++m) {
    d.markers[m] = board.to_board(y.segment<3>(static_cast<Eigen::Index>(3 * m)));
  }
  d.last_seen = t;
  d.sightings = 1;
  update_pose(d);
  return true;
}

bool StuckDarts::in_board(const model::DartState& z, const BoardFrame& face,
                          double face_radius) const {
  if (z.segment<3>(model::kVelX).norm() > params_.max_speed) return false;
  const Vec3 tip = face.to_board(model_.tip(z));
  return std::abs(tip.z()) <= params_.face_distance && tip.head<2>().norm() <= face_radius;
}

}  // namespace dartcatch::tracking
