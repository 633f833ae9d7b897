#pragma once
// The dart's body for collisions between darts (issue 19; shared/spec/PARAMETERS.md "Additions":
// Winmau Barbarian 20 g, overall ≈ 143 mm, barrel Ø ≈ 7 mm, flights ≈ 35 mm span over their
// 27 mm). A dart is two capsules along its axis e_zD (tip → flights, dart_model.hpp): the shaft
// — tip, barrel and shaft — from the tip T over length − flight_length with the barrel's radius
// (the thinner tip and shaft are covered by it: conservative), then the flights over the last
// flight_length with half their span as radius (a cross of two fins, covered by its disc).
//
// Used by the simulator (a dart whose body meets a stuck dart's is deflected) and by the
// rotation planner (the incoming dart's path must clear the stuck darts). Real-time safe: no
// allocation, no exceptions.

#include "common/types.hpp"

namespace dartcatch::model {

/// dart.yaml `body`. All zero (hand-built parameters without a body): a dart never collides.
struct DartBody {
  double length = 0.0;         ///< tip → end of the flights [m] (0.143)
  double barrel_radius = 0.0;  ///< [m] (3.5 mm)
  double flight_radius = 0.0;  ///< half the flights' span [m] (17.5 mm)
  double flight_length = 0.0;  ///< the flights' extent along the axis [m] (27 mm)
  double mass = 0.0;           ///< [kg] (20 g): a dart in the board adds it to the board's mass
};

/// A dart's pose for collisions: its tip and its unit axis from the tip to the flights.
struct DartPose {
  Vec3 tip = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
};

/// Closest points of the segments [p0, p1] and [q0, q1]: `on_p`, `on_q`; returns their distance
/// [m]. Degenerate segments (points) allowed.
double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, Vec3* on_p,
                        Vec3* on_q);

struct Clearance {
  double gap = 0.0;             ///< distance between the bodies' surfaces [m]; < 0: they meet
  Vec3 normal = Vec3::UnitX();  ///< unit, from b's closest point towards a's
  Vec3 contact = Vec3::Zero();  ///< the midpoint of the closest points [m]
};

/// The gap between dart a and dart b. With `a_path` > 0 [m] dart a also sweeps the last a_path
/// of its flight: its tip, its shaft's middle and both ends of its flights move back along the
/// unit `a_back` (against its velocity) — the volume a dart passes through before it sticks
/// (the planner: its path past the stuck darts; 0: the bodies as they are).
[[nodiscard]] Clearance clearance(const DartPose& a, const DartPose& b, const DartBody& body,
                                  double a_path = 0.0, const Vec3& a_back = Vec3::UnitZ());

}  // namespace dartcatch::model
