#include "ui/gl_mesh.hpp"

#include <cmath>
#include <numbers>

namespace dartcatch::ui {
namespace {
constexpr float kPi = std::numbers::pi_v<float>;
}  // namespace

V3 v3(const Vec3& v) { return {float(v.x()), float(v.y()), float(v.z())}; }

void push(GlMesh& m, const V3& p, const V3& n, const QColor& c) {
  m.push_back(GlVertex{{p.x(), p.y(), p.z()},
                       {n.x(), n.y(), n.z()},
                       {float(c.redF()), float(c.greenF()), float(c.blueF()), float(c.alphaF())}});
}

void add_line(GlMesh& m, const V3& a, const V3& b, const QColor& c) {
  push(m, a, {}, c);
  push(m, b, {}, c);
}

void basis(const V3& d, V3& u, V3& w) {
  const V3 ref = std::abs(d.y()) < 0.9f ? V3(0, 1, 0) : V3(1, 0, 0);
  u = V3::crossProduct(d, ref).normalized();
  w = V3::crossProduct(d, u).normalized();
}

void add_tube(GlMesh& m, const V3& a, const V3& b, float radius, const QColor& c, int sides) {
  const V3 d = b - a;
  if (d.length() < 1e-6f) return;
  V3 u, w;
  basis(d.normalized(), u, w);
  for (int k = 0; k < sides; ++k) {
    const float t0 = 2 * kPi * k / sides, t1 = 2 * kPi * (k + 1) / sides;
    const V3 n0 = std::cos(t0) * u + std::sin(t0) * w, n1 = std::cos(t1) * u + std::sin(t1) * w;
    push(m, a + radius * n0, n0, c);
    push(m, b + radius * n0, n0, c);
    push(m, b + radius * n1, n1, c);
    push(m, a + radius * n0, n0, c);
    push(m, b + radius * n1, n1, c);
    push(m, a + radius * n1, n1, c);
  }
}

void add_cylinder_z(GlMesh& m, float x, float y, float z0, float z1, float radius,
                    const QColor& side, const QColor& cap, int sides) {
  const V3 a(x, y, z0), b(x, y, z1);
  add_tube(m, a, b, radius, side, sides);
  for (int k = 0; k < sides; ++k) {
    const float t0 = 2 * kPi * k / sides, t1 = 2 * kPi * (k + 1) / sides;
    const V3 p0(std::cos(t0) * radius, std::sin(t0) * radius, 0);
    const V3 p1(std::cos(t1) * radius, std::sin(t1) * radius, 0);
    for (const auto& [c, nz] : {std::pair{a, -1.0f}, std::pair{b, 1.0f}}) {
      push(m, c, {0, 0, nz}, cap);
      push(m, c + p0, {0, 0, nz}, cap);
      push(m, c + p1, {0, 0, nz}, cap);
    }
  }
}

void add_box(GlMesh& m, const V3& centre, const V3& half, const QColor& c) {
  static const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                  {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  static const float normals[6][3] = {{-1, 0, 0}, {1, 0, 0},  {0, -1, 0},
                                      {0, 1, 0},  {0, 0, -1}, {0, 0, 1}};
  V3 corner[8];
  for (int i = 0; i < 8; ++i) {
    corner[i] = centre + V3((i & 4) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                            (i & 1) ? half.z() : -half.z());
  }
  for (int f = 0; f < 6; ++f) {
    const V3 n(normals[f][0], normals[f][1], normals[f][2]);
    const int* q = faces[f];
    for (int idx : {q[0], q[1], q[2], q[0], q[2], q[3]}) push(m, corner[idx], n, c);
  }
}

void add_sphere(GlMesh& m, const V3& centre, float radius, const QColor& c, int stacks,
                int slices) {
  auto point = [&](int i, int j) {
    const float th = kPi * i / stacks, ph = 2 * kPi * j / slices;
    return V3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
  };
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const V3 a = point(i, j), b = point(i + 1, j), d = point(i + 1, j + 1), e = point(i, j + 1);
      for (const V3& n : {a, b, d, a, d, e}) push(m, centre + radius * n, n, c);
    }
  }
}

void add_ring_z(GlMesh& m, const V3& centre, float r0, float r1, const QColor& c, int sides) {
  for (int k = 0; k < sides; ++k) {
    const float t0 = 2 * kPi * k / sides, t1 = 2 * kPi * (k + 1) / sides;
    const V3 a0 = centre + r0 * V3(std::cos(t0), std::sin(t0), 0);
    const V3 a1 = centre + r0 * V3(std::cos(t1), std::sin(t1), 0);
    const V3 b0 = centre + r1 * V3(std::cos(t0), std::sin(t0), 0);
    const V3 b1 = centre + r1 * V3(std::cos(t1), std::sin(t1), 0);
    for (const V3& p : {a0, b0, b1, a0, b1, a1}) push(m, p, {}, c);
  }
}

void add_ghost_board(GlMesh& m, const Pose& x, float zp, float r_face, const QColor& c) {
  const V3 centre{static_cast<float>(x[0]), static_cast<float>(x[1]), zp + 0.006f};
  add_ring_z(m, centre, r_face + 0.016f, r_face + 0.024f, c, 64);
  add_ring_z(m, centre, 0.014f, 0.018f, c, 24);
  const float phi = static_cast<float>(x[2]);
  const V3 up{-std::sin(phi), std::cos(phi), 0.0f};  // the board's +y rotated by φ
  add_tube(m, centre + 0.018f * up, centre + (r_face - 0.004f) * up, 0.0015f, c, 6);
}

}  // namespace dartcatch::ui
