#pragma once
/// @file Primitives.h
/// @brief The ray-tracing primitives converted to polygons (course notes 3.5), plus the
/// superquadric of 3.6.3: indexed triangle meshes in object coordinates (mm), counter-clockwise seen
/// from outside, with per-vertex normals evaluated from the exact surface.
///
/// Closed primitives are watertight: vertices are shared at seams, poles, rims and box edges (no
/// duplicate vertices), so every edge is in exactly two consistently oriented triangles. Where the
/// surface is smooth the vertex normal is the analytic normal of the exact surface at that vertex;
/// where it has a crease (cap rims, box edges and corners, the cone apex) a shared vertex cannot
/// carry every adjacent normal: it gets the normalised sum of the exact normals of the surface
/// pieces meeting there (unit, outward), and the mesh's corner normals (TriangleMesh::cornerNormals)
/// give each triangle the exact normal of its own piece at each corner, so views and the ray tracer
/// shade the creases sharp while the mesh stays watertight. Resolution parameters are clamped to their minimum;
/// dimensions must be positive (a contract: plugins validate parameters against their specs first).

#include "isolab/geom/PolygonSplit.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// Disc of @c radius in the plane z = 0, normal +z (an open surface: one boundary loop).
struct DiscSpec {
    double radius = 1;
    int segments = 32;  ///< n of the regular n-gon, ≥ 3
    PolygonSplit split = PolygonSplit::CentreVertex;
};
TriangleMesh disc(const DiscSpec& spec);

/// Cone frustum about +z from z = 0 (radius @c bottomRadius) to z = height (radius @c topRadius).
/// A zero radius makes a pointed end: a single apex vertex (the pointed cone). The cylinder is the
/// case bottomRadius == topRadius. Caps close the non-pointed ends with a centre-vertex disc.
struct ConeSpec {
    double bottomRadius = 1;
    double topRadius = 0;
    double height = 1;
    int segments = 32;  ///< around the axis, ≥ 3
    int stacks = 1;     ///< along the axis, ≥ 1
    bool capped = true;  ///< false: the open cone/cylinder (boundary loops at the non-pointed ends)
};
TriangleMesh cone(const ConeSpec& spec);

/// Cylinder of @c radius about +z from z = 0 to z = height.
struct CylinderSpec {
    double radius = 1;
    double height = 1;
    int segments = 32;
    int stacks = 1;
    bool capped = true;
};
TriangleMesh cylinder(const CylinderSpec& spec);

/// UV sphere about the origin: @c rings latitude bands between single pole vertices on ±z,
/// @c segments longitudes.
struct UvSphereSpec {
    double radius = 1;
    int rings = 16;     ///< ≥ 2
    int segments = 32;  ///< ≥ 3
};
TriangleMesh uvSphere(const UvSphereSpec& spec);

/// Icosphere: the icosahedron with each face split into 4^level triangles (edge midpoints shared),
/// projected onto the sphere. 20·4^level faces, 10·4^level + 2 vertices; near-uniform triangles.
struct IcosphereSpec {
    double radius = 1;
    int level = 3;  ///< ≥ 0
};
TriangleMesh icosphere(const IcosphereSpec& spec);

/// Torus about +z through the origin: tube of radius @c minorRadius around the circle of radius
/// @c majorRadius in the plane z = 0 (majorRadius > minorRadius > 0 for a ring torus).
/// Area 4π²Rr, volume 2π²Rr².
struct TorusSpec {
    double majorRadius = 1;
    double minorRadius = 0.25;
    int majorSegments = 48;  ///< around +z, ≥ 3
    int minorSegments = 24;  ///< around the tube, ≥ 3
};
TriangleMesh torus(const TorusSpec& spec);

/// Axis-aligned box [−halfX, halfX] × [−halfY, halfY] × [−halfZ, halfZ]; each face an n × n grid of
/// quads (two triangles each) sharing the vertices of its edges with the neighbouring faces.
struct BoxSpec {
    double halfX = 0.5, halfY = 0.5, halfZ = 0.5;
    int subdivisions = 1;  ///< quads along every edge, ≥ 1
};
TriangleMesh box(const BoxSpec& spec);

/// Superellipsoid (Barr 1981; course notes 3.6.3):
///   (|x/a|^(2/e) + |y/b|^(2/e))^(e/n) + |z/c|^(2/n) = 1,
/// with n the north–south exponent and e the east–west exponent. n = e = 1 is the ellipsoid with
/// semi-axes (a, b, c); exponents → 0 approach the box, 2 the octahedron-like diamond. The course's
/// (ax)^p + (by)^p + (cz)^p = 1 is n = e = 2/p. Normals are the normalised gradient of that implicit
/// function. Exponents must lie in (0, 2]: beyond 2 the surface has cusps with no normal.
struct SuperquadricSpec {
    double radiusX = 1, radiusY = 1, radiusZ = 1;  ///< a, b, c (mm)
    double northSouthExponent = 1;  ///< n
    double eastWestExponent = 1;    ///< e
    int rings = 24;                 ///< latitude bands between the poles, ≥ 2
    int segments = 48;              ///< longitudes, ≥ 3
};
TriangleMesh superquadric(const SuperquadricSpec& spec);

}  // namespace isolab::geom
