#pragma once
/// @file SceneDisplay.h
/// @brief What a view draws for a spline node that carries no mesh payload, decided once for the
/// app's 3-D view and isolab-view (the ray tracer intersects surfaces exactly instead):
/// - a "surface" node: its tessellation (geom::tessellateSurface) with a chordal error of 1/1000
///   of its control net's size (the bounding-box diagonal of its control points, which bounds the
///   surface: it lies in their convex hull), watertight when the surface is closed;
/// - a "curve" node: a thin tube along it (a 12-sided circle swept with rotation-minimising
///   frames, geom::sweep), radius 1/200 of its control polygon's size, the curve sampled within
///   1/1000 of it. A curve too tightly bent for that tube is drawn with a thinner one.
/// - a "primitive" node without a payload (a scene file written by hand, or by a program that
///   leaves tessellation to the reader): libgeom's tessellation of its shape (Primitives.h) at its
///   "resolution" (segments around; rings half as many), in the canonical frame of the exact
///   shape the ray tracer draws (sphere, torus and box about the origin, cylinder and cone along
///   +z from z = 0, disc in z = 0).
/// Meshes are in the node's own coordinates, as payloads are. Qt- and VTK-free.

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

/// Whether display meshes are made for nodes of this type ("curve", "surface", "primitive").
bool hasDisplayMesh(const std::string& type);

/// The display mesh of a curve or surface node (fails naming the node: a malformed spline, or a
/// tessellation beyond the views' limit of 4 million triangles).
Result<geom::TriangleMesh> displayMesh(const Node& node);

/// True when a primitive node's mesh payload has the bounding box of its exact shape in the
/// node's own frame (within a tenth of the shape's size: tessellations are inscribed), so it
/// stands for the same shape the ray tracer draws; false for a payload elsewhere (a preview in
/// another frame) or a property of the wrong kind. Nodes of other types and unknown shapes: true.
bool payloadMatchesShape(const Node& node);

}  // namespace isolab::plugin
