#pragma once
// Wrench feasibility of the 6-cable robot (thesis Sect. 3.1.3): which task-space wrenches the
// cables can exert at a pose with bounded cable forces.
//
// The producible set Z = {−J_ikᵀ τ : τ_min ≤ τ ≤ τ_max} (Eq. 2.11, 3.2) is a zonotope in
// (F_x [N], F_y [N], M_z [N·m]) with centre c = −J_ikᵀ (τ_min + τ_max)/2 and six generators
// g_i = −[J_ikᵀ]_i (τ_max,i − τ_min,i)/2. In 3-D each facet of Z is parallel to two generators, so
// the facet normals are among the 15 cross products g_i × g_j, and a point (or a convex set K) lies
// in Z iff its support value is at most Z's support h_Z(n) = n·c + Σ_k |n·g_k| for every ±normal.
// The test is exact (no sampling) and costs 15 normals × 6 dot products.
//
// Everything here is real-time safe: no allocation, no exceptions, fixed-size types.

#include <array>

#include "common/types.hpp"

namespace dartcatch::model {

class WrenchZonotope {
 public:
  static constexpr int kNumNormals = kNumCables * (kNumCables - 1) / 2;  ///< 15 pairs

  /// J: J_ik at the pose (6×3); per-cable force limits [N], tau_min ≤ tau_max.
  WrenchZonotope(const Jacobian& J, const CableVector& tau_min, const CableVector& tau_max);

  /// False if Z is not full-dimensional (J_ik rank < 3, or fewer than 3 non-degenerate
  /// generators): then margin() is meaningless.
  [[nodiscard]] bool full_dimensional() const { return full_dim_; }

  [[nodiscard]] const Wrench& centre() const { return centre_; }
  /// Generator k (3-vector), column k of −J_ikᵀ scaled by the half range of cable k.
  [[nodiscard]] const Vec3& generator(int k) const { return gen_[static_cast<std::size_t>(k)]; }
  /// Number of valid (non-degenerate) unit facet normals; normal(i) for i < num_normals().
  [[nodiscard]] int num_normals() const { return num_normals_; }
  [[nodiscard]] const Vec3& normal(int i) const { return normal_[static_cast<std::size_t>(i)]; }
  /// Half-width of Z along unit normal n: Σ_k |n·g_k| (support of Z − c).
  [[nodiscard]] double half_width(const Vec3& n) const;
  /// Support function h_Z(n) = max_{w ∈ Z} n·w.
  [[nodiscard]] double support(const Vec3& n) const { return n.dot(centre_) + half_width(n); }

  /// Signed distance-like margin of wrench f: min over unit facet normals n of
  /// half_width(n) − |n·(f − c)|, in the units of the wrench ((N, N, N·m) treated as one
  /// Euclidean space). ≥ 0 ⇔ f ∈ Z; < 0: f is outside and `normal` (if given) receives a
  /// separating direction with n·f > h_Z(n) (an infeasibility certificate for Eq. 3.2).
  [[nodiscard]] double margin(const Wrench& f, Vec3* normal = nullptr) const;

 private:
  Wrench centre_ = Wrench::Zero();
  std::array<Vec3, kNumCables> gen_{};
  std::array<Vec3, kNumNormals> normal_{};
  int num_normals_ = 0;
  bool full_dim_ = false;
};

/// A cylinder of wrenches {centre + (F, M) : ‖F‖ ≤ force_radius, |M| ≤ moment_max}, e.g.
/// gravity + m_EE·a with ‖a‖ ≤ a_max and |M_z| ≤ M_max.
struct WrenchCylinder {
  Wrench centre = Wrench::Zero();  ///< [N, N, N·m]
  double force_radius = 0.0;       ///< [N]
  double moment_max = 0.0;         ///< [N·m]

  /// Support function h_K(n) = n·centre + force_radius·‖n_xy‖ + moment_max·|n_z|.
  [[nodiscard]] double support(const Vec3& n) const;
};

struct WrenchSetCheck {
  bool contained = false;  ///< every wrench of the set is producible
  /// min over facet normals of h_Z(n) − h_K(n) (unit normals) [N, N·m mixed]; ≥ 0 ⇔ contained.
  double margin = 0.0;
  /// Largest α with centre + α·(K − centre) ⊆ Z (α ≥ 1 ⇔ contained; 0 if the centre itself is
  /// outside Z): the fraction of force_radius/moment_max the pose supports.
  double scale = 0.0;
};

/// Exact containment test K ⊆ Z by support functions over Z's facet normals.
/// Returns contained = false, margin = −∞, scale = 0 if Z is not full-dimensional.
[[nodiscard]] WrenchSetCheck check_wrench_set(const WrenchZonotope& Z, const WrenchCylinder& K);

}  // namespace dartcatch::model
