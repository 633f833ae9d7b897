#include "model/dart_body.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dartcatch::model {

double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, Vec3* on_p,
                        Vec3* on_q) {
  // Ericson, Real-Time Collision Detection, Sect. 5.1.9.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const Vec3 cp = p0 + s * d1, cq = q0 + t * d2;
  if (on_p != nullptr) *on_p = cp;
  if (on_q != nullptr) *on_q = cq;
  return (cp - cq).norm();
}

Clearance clearance(const DartPose& a, const DartPose& b, const DartBody& body, double a_path,
                    const Vec3& a_back) {
  const double shaft = std::max(0.0, body.length - body.flight_length);
  struct Part {
    Vec3 from, to;
    double radius;
  };
  const Vec3 flight_front = a.tip + shaft * a.axis, flight_end = a.tip + body.length * a.axis;
  const Vec3 middle = a.tip + 0.5 * shaft * a.axis;
  const Vec3 back = a_path * a_back;
  const Part pa[6] = {{a.tip, flight_front, body.barrel_radius},
                      {flight_front, flight_end, body.flight_radius},
                      {a.tip, a.tip + back, body.barrel_radius},
                      {middle, middle + back, body.barrel_radius},
                      {flight_front, flight_front + back, body.flight_radius},
                      {flight_end, flight_end + back, body.flight_radius}};
  const int parts = a_path > 0.0 ? 6 : 2;
  const Part pb[2] = {{b.tip, b.tip + shaft * b.axis, body.barrel_radius},
                      {b.tip + shaft * b.axis, b.tip + body.length * b.axis, body.flight_radius}};
  Clearance best;
  best.gap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < parts; ++i) {
    const Part& x = pa[i];
    for (const Part& y : pb) {
      Vec3 cx, cy;
      const double d = segment_distance(x.from, x.to, y.from, y.to, &cx, &cy);
      const double gap = d - x.radius - y.radius;
      if (gap < best.gap) {
        best.gap = gap;
        best.contact = 0.5 * (cx + cy);
        // Axes that touch exactly: any direction across b's axis.
        const Vec3 n = cx - cy;
        best.normal = d > 1e-12 ? Vec3(n / d) : b.axis.unitOrthogonal();
      }
    }
  }
  return best;
}

}  // namespace dartcatch::model
