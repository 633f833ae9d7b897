#include "tracking/marker_assignment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dartcatch::tracking {
namespace {

constexpr int kMaxNeighbours = 8;  // per marker in acquisition
constexpr int kMaxTriples = 16;    // candidate darts per frame before the disjoint pick

// The six orders of a triple (a, b, c) → (F, M, B).
constexpr std::array<std::array<int, 3>, 6> kPermutations{
    {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

struct Triple {
  std::array<int, 3> index;  // F, M, B
  double cost;
};

}  // namespace

int AssignedMarkers::count() const {
  return static_cast<int>(std::count_if(index.begin(), index.end(), [](int i) { return i >= 0; }));
}

Vec3 AssignedMarkers::centroid() const {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (int s = 0; s < kNumDartMarkers; ++s) {
    if (present(s)) {
      sum += position[static_cast<std::size_t>(s)];
      ++n;
    }
  }
  return n > 0 ? Vec3(sum / n) : Vec3::Zero();
}

MarkerAssignment::MarkerAssignment(const AssignmentParams& params, const MarkerGeometry& geometry)
    : params_(params), geometry_(geometry) {
  if (!(geometry.l_fm > 0.0) || !(geometry.l_mb > 0.0)) {
    throw std::invalid_argument("MarkerAssignment: marker spacings l_B and l_S must be positive");
  }
  const double separation = std::min(geometry.l_mb, std::abs(geometry.l_fm - geometry.l_mb));
  if (params.distance_tolerance >= 0.5 * separation) {
    throw std::invalid_argument(
        "MarkerAssignment: assignment.distance_tolerance must be below half the difference of "
        "the marker spacings, or the pairs F–M and M–B cannot be told apart");
  }
  if (params.acquisition_radius < geometry.l_fm + geometry.l_mb + params.distance_tolerance) {
    throw std::invalid_argument(
        "MarkerAssignment: assignment.acquisition_radius must exceed l_S + l_B + tolerance");
  }
}

bool MarkerAssignment::pair_matches(int slot_a, const Vec3& a, int slot_b, const Vec3& b) const {
  const int lo = std::min(slot_a, slot_b);
  const int hi = std::max(slot_a, slot_b);
  double expected = geometry_.l_fm + geometry_.l_mb;  // F–B
  if (lo == 0 && hi == 1) expected = geometry_.l_fm;  // F–M
  if (lo == 1 && hi == 2) expected = geometry_.l_mb;  // M–B
  return std::abs((a - b).norm() - expected) <= params_.distance_tolerance;
}

int MarkerAssignment::acquire(const CameraFrame& frame, const MarkerMask& excluded,
                              std::array<AssignedMarkers, kMaxDartsPerFrame>& out) const {
  const int n = std::clamp(frame.count, 0, kMaxFrameMarkers);
  const auto& mk = frame.markers;
  auto usable = [&](int i) {
    return !excluded.test(static_cast<std::size_t>(i)) &&
           finite(mk[static_cast<std::size_t>(i)].position);
  };
  auto pos = [&](int i) -> const Vec3& { return mk[static_cast<std::size_t>(i)].position; };
  const double r2 = params_.acquisition_radius * params_.acquisition_radius;
  const double l_fb = geometry_.l_fm + geometry_.l_mb;

  std::array<Triple, kMaxTriples> triples{};
  int num_triples = 0;
  for (int i = 0; i < n; ++i) {
    if (!usable(i)) continue;
    // Neighbourhood of marker i (Fig. 6.7a), only markers after i so each triple is seen once.
    std::array<int, kMaxNeighbours> nb{};
    int num_nb = 0;
    for (int j = i + 1; j < n && num_nb < kMaxNeighbours; ++j) {
      if (usable(j) && (pos(j) - pos(i)).squaredNorm() <= r2)
        nb[static_cast<std::size_t>(num_nb++)] = j;
    }
    for (int a = 0; a < num_nb; ++a) {
      for (int b = a + 1; b < num_nb; ++b) {
        const std::array<int, 3> idx{i, nb[static_cast<std::size_t>(a)],
                                     nb[static_cast<std::size_t>(b)]};
        // Fig. 6.7b: compare the pair distances with l_B, l_S, l_S + l_B for each order.
        double best = 1e300;
        std::array<int, 3> best_order{};
        for (const auto& perm : kPermutations) {
          const Vec3& f = pos(idx[static_cast<std::size_t>(perm[0])]);
          const Vec3& m = pos(idx[static_cast<std::size_t>(perm[1])]);
          const Vec3& bk = pos(idx[static_cast<std::size_t>(perm[2])]);
          const double e_fm = std::abs((f - m).norm() - geometry_.l_fm);
          const double e_mb = std::abs((m - bk).norm() - geometry_.l_mb);
          const double e_fb = std::abs((f - bk).norm() - l_fb);
          const double tol = params_.distance_tolerance;
          if (e_fm > tol || e_mb > tol || e_fb > tol) continue;
          const double cost = e_fm + e_mb + e_fb;
          if (cost < best) {
            best = cost;
            best_order = {idx[static_cast<std::size_t>(perm[0])],
                          idx[static_cast<std::size_t>(perm[1])],
                          idx[static_cast<std::size_t>(perm[2])]};
          }
        }
        if (best > 1e299) continue;
        if (num_triples < kMaxTriples) {
          triples[static_cast<std::size_t>(num_triples++)] = {best_order, best};
        } else {  // keep the best kMaxTriples
          auto worst =
              std::max_element(triples.begin(), triples.end(),
                               [](const Triple& x, const Triple& y) { return x.cost < y.cost; });
          if (best < worst->cost) *worst = {best_order, best};
        }
      }
    }
  }
  std::sort(triples.begin(), triples.begin() + num_triples,
            [](const Triple& x, const Triple& y) { return x.cost < y.cost; });

  // Disjoint darts, best fit first.
  MarkerMask used;
  int found = 0;
  for (int t = 0; t < num_triples && found < static_cast<int>(out.size()); ++t) {
    const Triple& tr = triples[static_cast<std::size_t>(t)];
    bool clash = false;
    for (int s : tr.index) clash = clash || used.test(static_cast<std::size_t>(s));
    if (clash) continue;
    AssignedMarkers& a = out[static_cast<std::size_t>(found++)];
    for (int s = 0; s < kNumDartMarkers; ++s) {
      const int i = tr.index[static_cast<std::size_t>(s)];
      used.set(static_cast<std::size_t>(i));
      const RawMarker& r = mk[static_cast<std::size_t>(i)];
      a.index[static_cast<std::size_t>(s)] = i;
      a.position[static_cast<std::size_t>(s)] = r.position;
      a.residual[static_cast<std::size_t>(s)] = r.has(kMarkerHasResidual) ? r.residual : -1.0;
    }
    a.cost = tr.cost;
  }
  return found;
}

AssignmentStatus MarkerAssignment::track(const CameraFrame& frame, const MarkerMask& excluded,
                                         const Eigen::Matrix<double, 9, 1>& predicted,
                                         const Vec3& predicted_com, AssignedMarkers& out) const {
  out.clear();
  if (!predicted.allFinite() || !finite(predicted_com)) return AssignmentStatus::kNone;
  const int n = std::clamp(frame.count, 0, kMaxFrameMarkers);
  const double gate2 = params_.max_prediction_error * params_.max_prediction_error;

  // Candidates per slot (Fig. 6.8a), nearest to the slot's prediction first.
  std::array<std::array<int, kMaxSlotCandidates>, kNumDartMarkers> cand{};
  std::array<std::array<double, kMaxSlotCandidates>, kNumDartMarkers> cand_d2{};
  std::array<int, kNumDartMarkers> num_cand{0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const RawMarker& r = frame.markers[static_cast<std::size_t>(i)];
    if (excluded.test(static_cast<std::size_t>(i)) || !finite(r.position)) continue;
    if (((r.position - predicted_com).cwiseAbs().array() > params_.search_box).any()) continue;
    for (int s = 0; s < kNumDartMarkers; ++s) {
      const double d2 = (r.position - predicted.segment<3>(3 * s)).squaredNorm();
      if (d2 > gate2) continue;
      auto& c = cand[static_cast<std::size_t>(s)];
      auto& cd = cand_d2[static_cast<std::size_t>(s)];
      int& k = num_cand[static_cast<std::size_t>(s)];
      int pos = k < kMaxSlotCandidates ? k : kMaxSlotCandidates;
      if (pos == kMaxSlotCandidates && d2 >= cd[kMaxSlotCandidates - 1]) continue;
      if (pos == kMaxSlotCandidates) --pos;  // replace the farthest
      while (pos > 0 && cd[static_cast<std::size_t>(pos - 1)] > d2) {
        c[static_cast<std::size_t>(pos)] = c[static_cast<std::size_t>(pos - 1)];
        cd[static_cast<std::size_t>(pos)] = cd[static_cast<std::size_t>(pos - 1)];
        --pos;
      }
      c[static_cast<std::size_t>(pos)] = i;
      cd[static_cast<std::size_t>(pos)] = d2;
      k = std::min(k + 1, kMaxSlotCandidates);
    }
  }

  // Best fit of 0..3 markers (Fig. 6.8b). Choice −1 leaves the slot empty.
  std::array<int, 3> best{-1, -1, -1};
  double best_cost = kNumDartMarkers * gate2;
  auto pos = [&](int i) -> const Vec3& {
    return frame.markers[static_cast<std::size_t>(i)].position;
  };
  for (int a = -1; a < num_cand[0]; ++a) {
    const int f = a < 0 ? -1 : cand[0][static_cast<std::size_t>(a)];
    const double cf = a < 0 ? gate2 : cand_d2[0][static_cast<std::size_t>(a)];
    for (int b = -1; b < num_cand[1]; ++b) {
      const int m = b < 0 ? -1 : cand[1][static_cast<std::size_t>(b)];
      if (m >= 0 && m == f) continue;
      if (f >= 0 && m >= 0 && !pair_matches(0, pos(f), 1, pos(m))) continue;
      const double cm = b < 0 ? gate2 : cand_d2[1][static_cast<std::size_t>(b)];
      for (int c = -1; c < num_cand[2]; ++c) {
        const int bk = c < 0 ? -1 : cand[2][static_cast<std::size_t>(c)];
        if (bk >= 0 && (bk == f || bk == m)) continue;
        if (bk >= 0 && f >= 0 && !pair_matches(0, pos(f), 2, pos(bk))) continue;
        if (bk >= 0 && m >= 0 && !pair_matches(1, pos(m), 2, pos(bk))) continue;
        const double cost = cf + cm + (c < 0 ? gate2 : cand_d2[2][static_cast<std::size_t>(c)]);
        if (cost < best_cost) {
          best_cost = cost;
          best = {f, m, bk};
        }
      }
    }
  }
  int assigned = 0;
  for (int s = 0; s < kNumDartMarkers; ++s) {
    const int i = best[static_cast<std::size_t>(s)];
    if (i < 0) continue;
    const RawMarker& r = frame.markers[static_cast<std::size_t>(i)];
    out.index[static_cast<std::size_t>(s)] = i;
    out.position[static_cast<std::size_t>(s)] = r.position;
    out.residual[static_cast<std::size_t>(s)] = r.has(kMarkerHasResidual) ? r.residual : -1.0;
    ++assigned;
  }
  out.cost = best_cost;
  if (assigned == 0) return AssignmentStatus::kNone;
  return assigned == kNumDartMarkers ? AssignmentStatus::kComplete : AssignmentStatus::kPartial;
}

}  // namespace dartcatch::tracking
