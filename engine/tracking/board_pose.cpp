#include "tracking/board_pose.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>

namespace dartcatch::tracking {

BoardPoseParams parse_board_pose_params(const ConfigNode& node) {
  BoardPoseParams p;
  p.gate = node.number("gate", 0.001, 0.1, "m");
  p.outlier = node.number("outlier", 1e-4, 0.05, "m");
  p.min_markers = static_cast<int>(node.integer("min_markers", 3, model::kMaxBoardMarkers));
  p.coast = node.number("coast", 0.0, 1.0, "s");
  node.reject_unknown_keys();
  if (p.outlier > p.gate) throw node.error("outlier", "must not exceed board.gate");
  return p;
}

const char* to_string(BoardPoseStatus s) {
  switch (s) {
    case BoardPoseStatus::kOk:
      return "ok";
    case BoardPoseStatus::kNoLayout:
      return "no board markers configured";
    case BoardPoseStatus::kTooFew:
      return "too few board markers seen";
    case BoardPoseStatus::kDegenerate:
      return "board markers collinear";
  }
  return "?";
}

namespace {

/// Rotation about +z by φ.
Matrix3 rot_z(double phi) {
  Matrix3 r = Matrix3::Identity();
  r(0, 0) = r(1, 1) = std::cos(phi);
  r(1, 0) = std::sin(phi);
  r(0, 1) = -r(1, 0);
  return r;
}

struct Fit {
  Matrix3 rotation;
  Vec3 translation;
  bool ok;
};

/// Kabsch: the rotation R and translation t minimising Σ |R b_i + t − p_i|² over the pairs with
/// use[i]. Degenerate (rank < 2 of the centred layout) → ok = false.
Fit kabsch(const std::array<Vec3, model::kMaxBoardMarkers>& b,
           const std::array<Vec3, model::kMaxBoardMarkers>& p,
           const std::array<bool, model::kMaxBoardMarkers>& use, int count) {
  Vec3 cb = Vec3::Zero(), cp = Vec3::Zero();
  int n = 0;
  for (int i = 0; i < count; ++i) {
    if (!use[static_cast<std::size_t>(i)]) continue;
    cb += b[static_cast<std::size_t>(i)];
    cp += p[static_cast<std::size_t>(i)];
    ++n;
  }
  cb /= n;
  cp /= n;
  Matrix3 h = Matrix3::Zero();  // cross-covariance Σ (b − b̄)(p − p̄)ᵀ
  for (int i = 0; i < count; ++i) {
    if (!use[static_cast<std::size_t>(i)]) continue;
    h += (b[static_cast<std::size_t>(i)] - cb) * (p[static_cast<std::size_t>(i)] - cp).transpose();
  }
  const Eigen::JacobiSVD<Matrix3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 sv = svd.singularValues();
  // The layout is planar, so the third singular value is ~0; two must be clearly non-zero.
  if (!(sv[1] > 1e-6 * std::max(sv[0], 1e-12))) return {Matrix3::Identity(), Vec3::Zero(), false};
  Matrix3 d = Matrix3::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Matrix3 r = svd.matrixV() * d * svd.matrixU().transpose();
  return {r, cp - r * cb, true};
}

}  // namespace

BoardPoseEstimator::BoardPoseEstimator(const BoardPoseParams& params,
                                       const model::BoardParams& board)
    : params_(params), count_(board.marker_count), surface_z_(board.surface_z) {
  for (int i = 0; i < count_; ++i) {
    const Vec2& m = board.markers[static_cast<std::size_t>(i)];
    layout_[static_cast<std::size_t>(i)] = Vec3(m.x(), m.y(), 0.0);
  }
}

const BoardPose& BoardPoseEstimator::step(const CameraFrame& frame, const Pose& prior) {
  out_.capture_time_ns = frame.capture_time_ns;
  out_.claimed.reset();
  out_.markers = 0;
  if (count_ == 0) {
    out_.status = BoardPoseStatus::kNoLayout;
    return out_;
  }
  // Where the markers are expected: the last fit moved on by the board's velocity, or the prior.
  const double dt = 1e-9 * static_cast<double>(frame.capture_time_ns - last_fit_.capture_time_ns);
  Matrix3 r_exp;
  Vec3 t_exp;
  if (have_last_ && dt >= 0.0 && dt <= params_.coast) {
    const Pose v = have_velocity_ ? velocity_ : Pose::Zero();
    r_exp = rot_z(v[2] * dt) * last_fit_.rotation;
    t_exp = last_fit_.translation + Vec3(v[0] * dt, v[1] * dt, 0.0);
  } else {
    r_exp = rot_z(prior[2]);
    t_exp = Vec3(prior[0], prior[1], surface_z_);
  }

  // Each expected marker takes the nearest unclaimed seen marker within the gate.
  std::array<Vec3, model::kMaxBoardMarkers> seen{};
  std::array<int, model::kMaxBoardMarkers> index{};
  std::array<bool, model::kMaxBoardMarkers> use{};
  int matched = 0;
  std::bitset<kMaxFrameMarkers> taken;
  for (int i = 0; i < count_; ++i) {
    const Vec3 e = r_exp * layout_[static_cast<std::size_t>(i)] + t_exp;
    int best = -1;
    double best_d = params_.gate;
    for (int k = 0; k < frame.count; ++k) {
      if (taken.test(static_cast<std::size_t>(k))) continue;
      const double d = (frame.markers[static_cast<std::size_t>(k)].position - e).norm();
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    use[static_cast<std::size_t>(i)] = best >= 0;
    index[static_cast<std::size_t>(i)] = best;
    if (best < 0) continue;
    taken.set(static_cast<std::size_t>(best));
    seen[static_cast<std::size_t>(i)] = frame.markers[static_cast<std::size_t>(best)].position;
    ++matched;
  }
  if (matched < params_.min_markers) {
    out_.status = BoardPoseStatus::kTooFew;
    return out_;
  }
  Fit fit = kabsch(layout_, seen, use, count_);
  // Once more without the markers the fit does not explain (a ghost or a dart marker in the
  // gate), if enough remain.
  if (fit.ok) {
    int kept = 0;
    std::array<bool, model::kMaxBoardMarkers> keep = use;
    for (int i = 0; i < count_; ++i) {
      const std::size_t s = static_cast<std::size_t>(i);
      if (!use[s]) continue;
      keep[s] = (fit.rotation * layout_[s] + fit.translation - seen[s]).norm() <= params_.outlier;
      kept += keep[s] ? 1 : 0;
    }
    if (kept < matched && kept >= params_.min_markers) {
      use = keep;
      matched = kept;
      fit = kabsch(layout_, seen, use, count_);
    }
  }
  if (!fit.ok) {
    out_.status = BoardPoseStatus::kDegenerate;
    return out_;
  }
  double sq = 0.0;
  for (int i = 0; i < count_; ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    if (!use[s]) continue;
    sq += (fit.rotation * layout_[s] + fit.translation - seen[s]).squaredNorm();
    out_.claimed.set(static_cast<std::size_t>(index[s]));
  }
  out_.status = BoardPoseStatus::kOk;
  out_.rotation = fit.rotation;
  out_.translation = fit.translation;
  out_.planar = Pose(fit.translation.x(), fit.translation.y(),
                     std::atan2(fit.rotation(1, 0), fit.rotation(0, 0)));
  out_.face_z = fit.translation.z();
  out_.markers = matched;
  out_.rms = std::sqrt(sq / matched);

  if (have_last_ && dt > 0.0 && dt <= params_.coast) {
    velocity_ = (out_.planar - last_fit_.planar) / dt;
    velocity_[2] = std::remainder(out_.planar[2] - last_fit_.planar[2], 2.0 * std::numbers::pi) / dt;
    have_velocity_ = true;
  } else {
    have_velocity_ = false;
  }
  last_fit_ = out_;
  have_last_ = true;
  return out_;
}

}  // namespace dartcatch::tracking
