#pragma once
// Marker assignment (thesis Sect. 6.3): find the dart's markers F, M, B in a raw frame Y[j].
//
// Without a prior (`acquire`): every marker's neighbourhood (radius acquisition_radius, the
// bounding boxes of Fig. 6.7a) is searched for triples whose three pairwise distances match
// l_FM = l_B, l_MB = l_S and l_FB = l_S + l_B (Eq. 6.10) within distance_tolerance; M is the
// vertex shared by the two shorter pairs, B the other end of the l_S pair. The thesis accepts a
// box with exactly three markers; we try every triple of the neighbourhood instead, so that a
// ghost next to the dart does not hide it, and keep the best fit (smallest distance error).
// Only complete triples are accepted without a prior.
//
// With a prior (`track`): markers inside the search box around r̂_D (Fig. 6.8a) and within
// max_prediction_error of their predicted position ŷ_i = h_i(ẑ⁻) are candidates for slot i; the
// assignment of 0..3 candidates to F, M, B (each marker used once) with the smallest cost
//   Σ_assigned ‖r − ŷ_i‖² + (number of empty slots)·max_prediction_error²
// whose assigned pairs all match the model distances wins (Fig. 6.8b).
//
// Markers with a non-finite coordinate are ignored. Real-time safe: no allocation, bounded loops
// (kMaxFrameMarkers markers, at most kMaxSlotCandidates candidates per slot).

#include <array>
#include <bitset>

#include "common/camera_frame.hpp"
#include "tracking/observer_params.hpp"

namespace dartcatch::tracking {

using MarkerMask = std::bitset<kMaxFrameMarkers>;  ///< markers of a frame, by index
inline constexpr int kNumDartMarkers = 3;          ///< F, M, B
inline constexpr int kMaxSlotCandidates = 4;       ///< per marker slot, nearest first
inline constexpr int kMaxDartsPerFrame = 4;        ///< complete darts `acquire` reports

/// The dart's markers found in one frame, in the order F, M, B.
struct AssignedMarkers {
  /// [m]; zero where missing (Eigen does not initialise: logs and replays compare bits)
  std::array<Vec3, kNumDartMarkers> position{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::array<double, kNumDartMarkers> residual{};      ///< ρ_i [m]; < 0: the source gave none
  std::array<int, kNumDartMarkers> index{-1, -1, -1};  ///< index in the frame, −1 = missing
  double cost = 0.0;  ///< acquire: Σ|distance error| [m]; track: the cost above [m²]

  [[nodiscard]] bool present(int slot) const { return index[static_cast<std::size_t>(slot)] >= 0; }
  [[nodiscard]] int count() const;
  [[nodiscard]] Vec3 centroid() const;  ///< mean of the present markers [m]
  void clear() {
    position.fill(Vec3::Zero());
    residual.fill(0.0);
    index = {-1, -1, -1};
    cost = 0.0;
  }
};

enum class AssignmentStatus {
  kComplete,  ///< all three markers assigned
  kPartial,   ///< one or two markers assigned (only with a prior)
  kNone,      ///< no valid match
};

/// Geometry the assignment needs: marker spacing along the dart axis (Eq. 6.10).
struct MarkerGeometry {
  double l_fm;  ///< ‖r_F − r_M‖ = l_B [m]
  double l_mb;  ///< ‖r_M − r_B‖ = l_S [m]
};

class MarkerAssignment {
 public:
  /// Throws std::invalid_argument if the geometry or tolerance cannot tell the pairs apart.
  MarkerAssignment(const AssignmentParams& params, const MarkerGeometry& geometry);

  /// Without prior: up to `out.size()` complete, disjoint darts, best fit first, skipping the
  /// markers in `excluded`. Returns how many were found. Real-time safe.
  int acquire(const CameraFrame& frame, const MarkerMask& excluded,
              std::array<AssignedMarkers, kMaxDartsPerFrame>& out) const;

  /// With prior: predicted markers ŷ = [r_F, r_M, r_B] (9) and centre of mass r̂_D [m].
  /// Real-time safe.
  [[nodiscard]] AssignmentStatus track(const CameraFrame& frame, const MarkerMask& excluded,
                                       const Eigen::Matrix<double, 9, 1>& predicted,
                                       const Vec3& predicted_com, AssignedMarkers& out) const;

  [[nodiscard]] const AssignmentParams& params() const { return params_; }
  [[nodiscard]] const MarkerGeometry& geometry() const { return geometry_; }

 private:
  [[nodiscard]] bool pair_matches(int slot_a, const Vec3& a, int slot_b, const Vec3& b) const;

  AssignmentParams params_;
  MarkerGeometry geometry_;
};

/// True if all three coordinates are finite.
[[nodiscard]] inline bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace dartcatch::tracking
