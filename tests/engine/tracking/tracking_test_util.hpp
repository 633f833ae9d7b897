#pragma once
// Shared helpers of the tracking tests: the shipped models and hand-made frames.

#include <random>

#include "common/camera_frame.hpp"
#include "model/dart_model.hpp"
#include "support/sweep.hpp"
#include "support/test_config.hpp"
#include "tracking/marker_assignment.hpp"

namespace dartcatch::tracking::test_util {

using test::sweep;

inline const model::DartModel& dart_model() {
  static const model::DartModel m(test::shipped_config().dart);
  return m;
}

inline MarkerGeometry geometry() {
  const auto& d = test::shipped_config().dart;
  return {d.l_B, d.l_S};
}

/// A dart state at position r [m] with attitude ϑ, ψ [rad], velocity v [m/s].
inline model::DartState dart_state(const Vec3& r, double theta = 0.0, double psi = 0.0,
                                   const Vec3& v = Vec3::Zero()) {
  model::DartState z = model::DartState::Zero();
  z.head<3>() = r;
  z.segment<3>(3) = v;
  z[model::kPitch] = theta;
  z[model::kYaw] = psi;
  return z;
}

inline RawMarker raw(const Vec3& p, double residual = 3e-4) {
  RawMarker m;
  m.position = p;
  m.residual = residual;
  m.flags = kMarkerHasResidual;
  return m;
}

/// Adds the three markers of z to the frame (with noise σ [m]); returns their indices F, M, B.
inline std::array<int, 3> add_dart(CameraFrame& f, const model::DartState& z, std::mt19937& rng,
                                   double sigma = 0.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  const model::MarkerVector y = dart_model().markers(z);
  std::array<int, 3> idx{};
  for (int i = 0; i < 3; ++i) {
    idx[static_cast<std::size_t>(i)] = f.count;
    f.add(raw(Vec3(y.segment<3>(3 * i)) + sigma * Vec3(n(rng), n(rng), n(rng))));
  }
  return idx;
}

/// Shuffles the frame's markers; `idx` (frame indices) is remapped accordingly.
inline void shuffle(CameraFrame& f, std::mt19937& rng, std::array<int, 3>* idx = nullptr,
                    std::array<int, 3>* idx2 = nullptr) {
  std::vector<int> perm(static_cast<std::size_t>(f.count));
  for (int i = 0; i < f.count; ++i) perm[static_cast<std::size_t>(i)] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  CameraFrame g = f;
  std::vector<int> where(perm.size());
  for (int i = 0; i < f.count; ++i) {
    g.markers[static_cast<std::size_t>(i)] =
        f.markers[static_cast<std::size_t>(perm[static_cast<std::size_t>(i)])];
    where[static_cast<std::size_t>(perm[static_cast<std::size_t>(i)])] = i;
  }
  for (auto* p : {idx, idx2}) {
    if (p == nullptr) continue;
    for (int& i : *p) {
      if (i >= 0) i = where[static_cast<std::size_t>(i)];
    }
  }
  f = g;
}

}  // namespace dartcatch::tracking::test_util
