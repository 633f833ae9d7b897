#pragma once
// Triangle and line meshes of the 3D view (BoardView3D): the vertex layout and the primitives
// the scene is built from (lines, tubes, cylinders, boxes, spheres, rings, the re-run's ghost
// board). Geometry for drawing only, in the robot frame [m]; no OpenGL calls here.

#include <QColor>
#include <QVector3D>
#include <vector>

#include "common/types.hpp"

namespace dartcatch::ui {

/// One vertex of the lit geometry; a zero normal draws the colour unlit (lines, overlays).
struct GlVertex {
  float p[3];
  float n[3];
  float c[4];
};
using GlMesh = std::vector<GlVertex>;
using V3 = QVector3D;

[[nodiscard]] V3 v3(const Vec3& v);
void push(GlMesh& m, const V3& p, const V3& n, const QColor& c);
/// An unlit line segment (two vertices of a GL_LINES mesh).
void add_line(GlMesh& m, const V3& a, const V3& b, const QColor& c);
/// Two unit vectors perpendicular to d (and to each other).
void basis(const V3& d, V3& u, V3& w);
/// A lit tube (cylinder without caps) from a to b.
void add_tube(GlMesh& m, const V3& a, const V3& b, float radius, const QColor& c, int sides = 10);
/// A closed cylinder along z with centre (x, y), from z0 to z1.
void add_cylinder_z(GlMesh& m, float x, float y, float z0, float z1, float radius,
                    const QColor& side, const QColor& cap, int sides = 48);
void add_box(GlMesh& m, const V3& centre, const V3& half, const QColor& c);
void add_sphere(GlMesh& m, const V3& centre, float radius, const QColor& c, int stacks = 8,
                int slices = 14);
/// A flat ring (annulus) in the plane z = centre.z(), facing +z.
void add_ring_z(GlMesh& m, const V3& centre, float r0, float r1, const QColor& c, int sides = 40);
/// Replay: the re-run's board as a ghost outline at pose x — a ring just outside the face's rim
/// (outside the shaped set-point's ring, which sits at +4…12 mm), the bull and a spoke to the top
/// of segment 20 (so that φ shows), just in front of the face plane z_p.
void add_ghost_board(GlMesh& m, const Pose& x, float zp, float r_face, const QColor& c);

}  // namespace dartcatch::ui
