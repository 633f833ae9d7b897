#include "sim/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace dartcatch::sim {

CameraModel::CameraModel(const CameraParams& params) : params_(params) {
  const double p_miss = params_.missing_probability;
  // Two-state chain with stationary missing fraction p and mean burst 1/q: leave with q, enter
  // with p q / (1 − p), so that p = enter / (enter + leave).
  p_leave_ = 1.0 / params_.missing_mean_burst;
  p_enter_ = p_miss >= 1.0 ? 1.0 : p_miss * p_leave_ / (1.0 - p_miss);
  reset();
}

void CameraModel::reset() {
  missing_.fill(false);
  last_arrival_ = -1e300;
}

bool CameraModel::add(ThrowRng& rng, const Vec3& r, CameraFrame& out) const {
  RawMarker m;
  const Vec3& s = params_.noise_sigma;
  // The z, y, x draw order keeps the seeds of the synthetic throws of earlier sessions.
  const double nz = rng.normal(), ny = rng.normal(), nx = rng.normal();
  m.position = r + Vec3(s.x() * nx, s.y() * ny, s.z() * nz);
  m.residual = params_.residual_scale * (0.5 + rng.uniform());
  m.flags = kMarkerHasResidual;
  return out.add(m);
}

bool CameraModel::missing(ThrowRng& rng, std::size_t i) {
  bool& miss = missing_[i];
  miss = miss ? (rng.uniform() >= p_leave_) : (rng.uniform() < p_enter_);
  return miss;
}

void CameraModel::insert(ThrowRng& rng, std::span<const Vec3> markers, CameraFrame& out) {
  for (std::size_t i = 0; i < markers.size() && i < missing_.size(); ++i) {
    if (missing(rng, i) || !add(rng, markers[i], out)) continue;
    const int last = out.count - 1;
    const int j = std::min(last, static_cast<int>(std::floor(rng.uniform() * (last + 1))));
    std::swap(out.markers[static_cast<std::size_t>(last)],
              out.markers[static_cast<std::size_t>(j)]);
  }
}

void CameraModel::corrupt(ThrowRng& rng, double t, std::span<const Vec3> true_markers,
                          std::span<const Vec3> static_markers, CameraFrame& out,
                          std::uint32_t occluded, std::span<const Vec3> reflections) {
  out.clear();
  out.capture_time_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  const double latency = rng.uniform(params_.latency_min, params_.latency_max);
  double arrival = t + latency + params_.latency_jitter * rng.normal();
  arrival = std::max({arrival, t + params_.latency_min, last_arrival_});
  last_arrival_ = arrival;
  out.arrival_time_ns = static_cast<std::int64_t>(std::llround(arrival * 1e9));

  std::size_t chain = 0;
  auto visible = [&](const Vec3& r) {
    if (chain >= missing_.size()) return;
    const bool hidden = chain < 32 && ((occluded >> chain) & 1u) != 0;
    if (!missing(rng, chain++) && !hidden) add(rng, r, out);
  };
  for (const Vec3& r : true_markers) visible(r);
  for (const Vec3& r : static_markers) visible(r);

  const int ghosts =
      static_cast<int>(std::floor(rng.uniform(0.0, params_.ghosts_max + 1.0 - 1e-12)));
  for (int k = 0; k < ghosts; ++k) {
    RawMarker m;
    for (int a = 0; a < 3; ++a) {
      m.position[a] = rng.uniform(params_.ghost_min[a], params_.ghost_max[a]);
    }
    m.residual = params_.residual_scale * (0.5 + rng.uniform());
    m.flags = kMarkerHasResidual;
    out.add(m);
  }
  for (const Vec3& r : reflections) add(rng, r, out);
  for (int i = out.count - 1; i > 0; --i) {  // the source's order means nothing
    const int j = static_cast<int>(std::floor(rng.uniform() * (i + 1)));
    std::swap(out.markers[static_cast<std::size_t>(i)],
              out.markers[static_cast<std::size_t>(std::min(j, i))]);
  }
}

}  // namespace dartcatch::sim
