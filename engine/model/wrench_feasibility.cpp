#include "model/wrench_feasibility.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dartcatch::model {
namespace {

// Two generators are treated as parallel (no facet normal) below this sine of their angle.
constexpr double kParallelSine = 1e-12;
// Z counts as flat if no normal sees the remaining generators beyond this fraction of the
// largest generator.
constexpr double kFlatFraction = 1e-9;

}  // namespace

WrenchZonotope::WrenchZonotope(const Jacobian& J, const CableVector& tau_min,
                               const CableVector& tau_max) {
  const CableVector mid = 0.5 * (tau_min + tau_max);
  const CableVector half = 0.5 * (tau_max - tau_min);
  centre_ = -J.transpose() * mid;  // Eq. 2.11: f = −J_ikᵀ τ
  double scale = 0.0;
  for (int k = 0; k < kNumCables; ++k) {
    gen_[static_cast<std::size_t>(k)] = -J.row(k).transpose() * half[k];
    scale = std::max(scale, gen_[static_cast<std::size_t>(k)].norm());
  }
  num_normals_ = 0;
  full_dim_ = false;
  if (!(scale > 0.0) || !std::isfinite(scale)) return;
  for (int i = 0; i < kNumCables; ++i) {
    for (int j = i + 1; j < kNumCables; ++j) {
      const Vec3& gi = gen_[static_cast<std::size_t>(i)];
      const Vec3& gj = gen_[static_cast<std::size_t>(j)];
      const Vec3 n = gi.cross(gj);
      const double nn = n.norm();
      if (!(nn > kParallelSine * gi.norm() * gj.norm())) continue;
      const Vec3 u = n / nn;
      normal_[static_cast<std::size_t>(num_normals_++)] = u;
      if (!full_dim_) {
        double rest = 0.0;
        for (int k = 0; k < kNumCables; ++k)
          rest += std::abs(u.dot(gen_[static_cast<std::size_t>(k)]));
        full_dim_ = rest > kFlatFraction * scale;
      }
    }
  }
}

double WrenchZonotope::half_width(const Vec3& n) const {
  double h = 0.0;
  for (const Vec3& g : gen_) h += std::abs(n.dot(g));
  return h;
}

double WrenchZonotope::margin(const Wrench& f, Vec3* normal) const {
  if (!full_dim_) return -std::numeric_limits<double>::infinity();
  const Wrench d = f - centre_;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < num_normals_; ++i) {
    const Vec3& n = normal_[static_cast<std::size_t>(i)];
    const double p = n.dot(d);
    const double m = half_width(n) - std::abs(p);
    if (m < best) {
      best = m;
      if (normal != nullptr) *normal = p >= 0.0 ? n : Vec3(-n);
    }
  }
  return best;
}

double WrenchCylinder::support(const Vec3& n) const {
  return n.dot(centre) + force_radius * n.head<2>().norm() + moment_max * std::abs(n.z());
}

WrenchSetCheck check_wrench_set(const WrenchZonotope& Z, const WrenchCylinder& K) {
  WrenchSetCheck out;
  if (!Z.full_dimensional()) {
    out.margin = -std::numeric_limits<double>::infinity();
    return out;
  }
  const WrenchCylinder spread{Wrench::Zero(), K.force_radius, K.moment_max};
  double margin = std::numeric_limits<double>::infinity();
  double scale = std::numeric_limits<double>::infinity();
  const Wrench d = K.centre - Z.centre();
  for (int i = 0; i < Z.num_normals(); ++i) {
    for (double sign : {1.0, -1.0}) {
      const Vec3 n = sign * Z.normal(i);
      const double room = Z.half_width(n) - n.dot(d);  // h_Z(n) − n·centre_K
      const double need = spread.support(n);           // h_{K − centre_K}(n) ≥ 0
      margin = std::min(margin, room - need);
      if (need > 0.0)
        scale = std::min(scale, room / need);
      else if (room < 0.0)
        scale = 0.0;
    }
  }
  out.margin = margin;
  out.scale = std::max(0.0, scale);
  out.contained = margin >= 0.0;
  return out;
}

}  // namespace dartcatch::model
