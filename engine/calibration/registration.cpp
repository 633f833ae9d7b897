#include "calibration/registration.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "calibration/board_sighting.hpp"
#include "calibration/least_squares.hpp"

namespace dartcatch::calibration {
namespace {

/// R(φ) b.
Vec2 turn(double phi, const Vec2& b) {
  const double c = std::cos(phi), s = std::sin(phi);
  return Vec2(c * b.x() - s * b.y(), s * b.x() + c * b.y());
}

/// Kabsch on the pairs with use[k]: R, t minimising Σ |R p_k + t − r_k|².
bool kabsch(const std::vector<Vec3>& p, const std::vector<Vec3>& r, const std::vector<bool>& use,
            Matrix3& rot, Vec3& t) {
  Vec3 cp = Vec3::Zero(), cr = Vec3::Zero();
  int n = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!use[k]) continue;
    cp += p[k];
    cr += r[k];
    ++n;
  }
  if (n < 3) return false;
  cp /= n;
  cr /= n;
  Matrix3 h = Matrix3::Zero();  // Σ (p − p̄)(r − r̄)ᵀ
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (use[k]) h += (p[k] - cp) * (r[k] - cr).transpose();
  }
  const Eigen::JacobiSVD<Matrix3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 sv = svd.singularValues();
  if (!(sv[1] > 1e-9 * std::max(sv[0], 1e-15))) return false;  // collinear
  Matrix3 d = Matrix3::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  rot = svd.matrixV() * d * svd.matrixU().transpose();
  t = cr - rot * cp;
  return true;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

Standstill standstill(const config::Config& config, const Recording& rec, double from, double to,
                      const CameraRegistration& registration) {
  Standstill s;
  s.seen.fill(Vec3::Zero());  // Eigen's default constructor leaves them uninitialised
  int n = 0;
  for (const PoseSample& f : rec.fk) {
    if (f.time < from || f.time > to) continue;
    s.fk += f.pose;
    ++n;
  }
  if (n > 0) s.fk /= n;
  const BoardSightings seen = sight_board(config, rec, from, to, registration);
  s.frames_total = seen.frames;
  s.board_fits = static_cast<int>(seen.valid.size());
  for (const BoardSighting& b : seen.valid) {
    for (int i = 0; i < seen.layout; ++i) {
      const std::size_t u = static_cast<std::size_t>(i);
      if (!b.used.test(u)) continue;
      s.seen[u] += b.marker[u];
      ++s.frames[u];
    }
  }
  for (int i = 0; i < seen.layout; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    if (s.frames[u] > 0) s.seen[u] /= s.frames[u];
  }
  return s;
}

std::vector<Pose> registration_poses(const Pose& home, int n, double radius, double phi) {
  // Points on two rings (radius and half of it), turned by the golden angle, φ alternating.
  std::vector<Pose> poses;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double a = golden * k;
    const double rho = (k % 3 == 2) ? 0.5 * radius : radius;
    const double turn_phi = (k % 2 == 0 ? 1.0 : -1.0) * phi * ((k % 4 < 2) ? 1.0 : 0.5);
    poses.push_back(home + Pose(rho * std::cos(a), rho * std::sin(a), turn_phi));
  }
  return poses;
}

RigidFit fit_rigid(const std::vector<Vec3>& p, const std::vector<Vec3>& r, double floor) {
  RigidFit f;
  std::vector<bool> use(p.size(), true);
  for (int round = 0; round < 10; ++round) {
    if (!kabsch(p, r, use, f.rotation, f.translation)) return f;
    std::vector<double> res(p.size());
    std::vector<double> kept;
    for (std::size_t k = 0; k < p.size(); ++k) {
      res[k] = (f.rotation * p[k] + f.translation - r[k]).norm();
      if (use[k]) kept.push_back(res[k]);
    }
    const double bound = std::max(floor, 4.0 * 1.4826 * median(kept));
    bool changed = false;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const bool u = res[k] <= bound;
      changed = changed || (u != use[k]);
      use[k] = u;
    }
    if (!changed) break;
  }
  double sq = 0.0;
  f.used = f.rejected = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!use[k]) {
      ++f.rejected;
      continue;
    }
    sq += (f.rotation * p[k] + f.translation - r[k]).squaredNorm();
    ++f.used;
  }
  f.ok = f.used >= 3;
  f.rms = f.used > 0 ? std::sqrt(sq / f.used) : 0.0;
  f.inlier = use;
  return f;
}

CameraCalibration identify_cameras(const config::Config& config,
                                   const std::vector<Standstill>& stills,
                                   const CameraRegistration& configured,
                                   const RegistrationOptions& o) {
  CameraCalibration c;
  c.registration = configured;
  c.poses = static_cast<int>(stills.size());
  const model::BoardParams& board = config.board;
  std::ostringstream os;
  if (board.marker_count < 3) {
    c.message = "board.yaml lists fewer than 3 board markers: the cameras cannot see the board";
    return c;
  }
  if (c.poses < o.min_poses) {
    os << "too few poses: " << c.poses << " given, at least " << o.min_poses << " needed";
    c.message = os.str();
    return c;
  }
  for (std::size_t j = 0; j < stills.size(); ++j) {
    const Standstill& s = stills[j];
    for (int i = 0; i < board.marker_count; ++i) {
      const int seen = s.frames[static_cast<std::size_t>(i)];
      if (s.frames_total == 0 || seen < o.min_seen * s.frames_total) {
        os << "board marker " << i << " (board.yaml markers[" << i << "]) is missing at pose " << j
           << ": seen in " << seen << " of " << s.frames_total << " frames";
        c.message = os.str();
        return c;
      }
    }
  }
  // The pairs: p seen (cameras' frame), and for each the pose and layout point it belongs to.
  std::vector<Vec3> p;
  std::vector<std::pair<std::size_t, std::size_t>> index;  // (standstill, marker)
  for (std::size_t j = 0; j < stills.size(); ++j) {
    for (int i = 0; i < board.marker_count; ++i) {
      p.push_back(stills[j].seen[static_cast<std::size_t>(i)]);
      index.emplace_back(j, static_cast<std::size_t>(i));
    }
  }
  // Where the configuration and x̂ put marker k, for the mounting (d, α).
  auto predicted = [&](std::size_t k, const Vec2& d, double alpha, double face) {
    const Pose& x = stills[index[k].first].fk;
    const Vec2 xy =
        x.head<2>() + turn(x[2], d) + turn(x[2] + alpha, board.markers[index[k].second]);
    return Vec3(xy.x(), xy.y(), face);
  };
  std::vector<Vec3> r(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    r[k] = predicted(k, board.mount_offset, board.mount_angle, board.surface_z);
  {
    const Matrix3 r0 = rotation_from_vector(configured.rotation);
    double sq = 0.0;
    std::vector<double> pose_sq(stills.size(), 0.0);
    std::vector<int> pose_n(stills.size(), 0);
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double e2 = (r0 * p[k] + configured.translation - r[k]).squaredNorm();
      sq += e2;
      pose_sq[index[k].first] += e2;
      ++pose_n[index[k].first];
    }
    c.rms_before = std::sqrt(sq / static_cast<double>(p.size()));
    for (std::size_t j = 0; j < stills.size(); ++j) {
      c.pose_rms_before.push_back(pose_n[j] > 0 ? std::sqrt(pose_sq[j] / pose_n[j]) : 0.0);
    }
  }
  // Start: Kabsch with the configured mounting (and its outliers).
  RigidFit start = fit_rigid(p, r);
  if (!start.ok) {
    c.message = "the rigid fit is degenerate: the board markers of the poses are collinear";
    return c;
  }
  // Then all together: θ = [ω (3), t_x, t_y, d (2), α, z_f]; t_z stays as configured and the
  // face plane z_f is fitted in its place (only their difference shows).
  const double tz = configured.translation.z();
  std::vector<bool> use = start.inlier;
  Eigen::VectorXd th(9);
  th << rotation_vector(start.rotation), start.translation.x(), start.translation.y(),
      board.mount_offset.x(), board.mount_offset.y(), board.mount_angle,
      board.surface_z + start.translation.z() - tz;
  // The board step: the registration as configured, only the mounting and the face free.
  const int first_free = o.board_only ? 5 : 0;
  if (o.board_only) {
    th.head<3>() = configured.rotation;
    th[3] = configured.translation.x();
    th[4] = configured.translation.y();
    th[8] = board.surface_z;
  }
  const Eigen::VectorXd fixed = th;
  auto full = [&](const Eigen::VectorXd& free) {
    Eigen::VectorXd x = fixed;
    x.tail(9 - first_free) = free;
    return x;
  };
  auto residuals = [&](const Eigen::VectorXd& x, Eigen::VectorXd& res) {
    const Matrix3 rot = rotation_from_vector(x.head<3>());
    const Vec3 t(x[3], x[4], tz);
    const Vec2 d(x[5], x[6]);
    std::size_t n = 0;
    for (std::size_t k = 0; k < p.size(); ++k) n += use[k] ? 1 : 0;
    res.resize(static_cast<Eigen::Index>(3 * n));
    Eigen::Index m = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (!use[k]) continue;
      res.segment<3>(m) = rot * p[k] + t - predicted(k, d, x[7], x[8]);
      m += 3;
    }
    return true;
  };
  const ResidualFunction f = [&](const Eigen::VectorXd& free, Eigen::VectorXd& res,
                                 Eigen::MatrixXd* jac) {
    residuals(full(free), res);
    if (jac != nullptr) {  // central differences
      jac->resize(res.size(), free.size());
      Eigen::VectorXd hi, lo;
      for (Eigen::Index q = 0; q < free.size(); ++q) {
        Eigen::VectorXd a = free, b = free;
        a[q] += 1e-7;
        b[q] -= 1e-7;
        residuals(full(a), hi);
        residuals(full(b), lo);
        jac->col(q) = (hi - lo) / 2e-7;
      }
    }
    return true;
  };
  LmResult lm;
  for (int round = 0; round < 5; ++round) {
    lm = levenberg_marquardt(f, Eigen::VectorXd(th.tail(9 - first_free)));
    if (lm.status == LmStatus::kFailed) {
      c.message = "the registration fit failed (a singular normal matrix: poses too alike?)";
      return c;
    }
    th = full(lm.x);
    // Drop the pairs the fit does not explain (robust bound), and refit if that changed.
    const Matrix3 rot = rotation_from_vector(th.head<3>());
    const Vec3 t(th[3], th[4], tz);
    std::vector<double> res(p.size()), kept;
    for (std::size_t k = 0; k < p.size(); ++k) {
      res[k] = (rot * p[k] + t - predicted(k, Vec2(th[5], th[6]), th[7], th[8])).norm();
      if (use[k]) kept.push_back(res[k]);
    }
    const double bound = std::max(5e-4, 4.0 * 1.4826 * median(kept));
    bool changed = false;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const bool u = res[k] <= bound;
      changed = changed || u != use[k];
      use[k] = u;
    }
    c.iterations += lm.iterations;
    if (!changed) break;
  }
  const Matrix3 rot = rotation_from_vector(th.head<3>());
  const Vec3 t(th[3], th[4], tz);
  double sq = 0.0;
  c.fit = RigidFit{};
  std::vector<double> pose_sq(stills.size(), 0.0);
  std::vector<int> pose_n(stills.size(), 0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 q = rot * p[k] + t;
    if (!use[k]) {
      ++c.fit.rejected;
      continue;
    }
    const double e2 = (q - predicted(k, Vec2(th[5], th[6]), th[7], th[8])).squaredNorm();
    sq += e2;
    pose_sq[index[k].first] += e2;
    ++pose_n[index[k].first];
    ++c.fit.used;
  }
  for (std::size_t j = 0; j < stills.size(); ++j) {
    c.pose_rms_after.push_back(pose_n[j] > 0 ? std::sqrt(pose_sq[j] / pose_n[j]) : 0.0);
  }
  c.fit.ok = c.fit.used >= 3;
  c.fit.rotation = rot;
  c.fit.translation = t;
  c.fit.rms = c.fit.used > 0 ? std::sqrt(sq / c.fit.used) : 0.0;
  c.fit.inlier = use;
  c.face_z = th[8];
  c.registration.rotation = th.head<3>();
  c.registration.translation = t;
  c.mount_offset = Vec2(th[5], th[6]);
  c.mount_angle = th[7];
  if (lm.covariance.size() > 0) {
    Eigen::VectorXd ci = Eigen::VectorXd::Zero(9);
    ci.tail(9 - first_free) = 1.96 * lm.covariance.diagonal().cwiseSqrt();
    c.rotation_ci95 = ci.head<3>();
    c.translation_ci95 = Vec3(ci[3], ci[4], 0.0);
    c.mount_offset_ci95 = Vec2(ci[5], ci[6]);
    c.mount_angle_ci95 = ci[7];
    c.face_z_ci95 = ci[8];
  }
  c.ok = c.fit.ok;
  if (!c.ok) c.message = "too few board markers left after the outliers";
  return c;
}

std::vector<Standstill> record_standstills(CommissioningRig& rig, const config::Config& config,
                                           const std::vector<Pose>& poses, double hold,
                                           double window, const CameraRegistration& registration) {
  rig.enable();
  std::vector<double> ends;
  for (const Pose& x : poses) {
    (void)rig.move_to(x, true, hold);
    ends.push_back(rig.time());
  }
  rig.finish();
  std::vector<Standstill> out;
  for (double end : ends)
    out.push_back(standstill(config, rig.recording(), end - window, end, registration));
  return out;
}

}  // namespace dartcatch::calibration
