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
/// Meshes are in the node's own coordinates, as payloads are. Qt- and VTK-free.

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

/// Whether display meshes are made for nodes of this type ("curve", "surface").
bool hasDisplayMesh(const std::string& type);

/// The display mesh of a curve or surface node (fails naming the node: a malformed spline, or a
/// tessellation beyond the views' limit of 4 million triangles).
Result<geom::TriangleMesh> displayMesh(const Node& node);

}  // namespace isolab::plugin
