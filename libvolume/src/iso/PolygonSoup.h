#pragma once
// Internal: OpenVDB volumeToMesh's output (points, triangles, quads) as one triangle mesh, for the
// implicit polygoniser and the sparse volume's isosurface. A template over the containers, so the
// OpenVDB headers stay in the .cpp files that call it.
#include <cstdint>

#include "isolab/geom/TriangleMesh.h"

namespace isolab::volume::detail {

/// Each point a position, each quad split along its 0–2 diagonal, in volumeToMesh's order;
/// @p reversed flips every winding (volumeToMesh winds counter-clockwise seen from the side above
/// the level, so grids whose inside is below the level need it).
template <class Points, class Triangles, class Quads>
geom::TriangleMesh meshFromPolygons(const Points& points, const Triangles& triangles, const Quads& quads, bool reversed) {
    geom::TriangleMesh mesh;
    mesh.positions.reserve(points.size());
    for (const auto& p : points) mesh.positions.push_back({p.x(), p.y(), p.z()});
    mesh.triangles.reserve(triangles.size() + 2 * quads.size());
    const auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        if (reversed) mesh.triangles.push_back({a, c, b});
        else mesh.triangles.push_back({a, b, c});
    };
    for (const auto& t : triangles) add(t[0], t[1], t[2]);
    for (const auto& q : quads) {
        add(q[0], q[1], q[2]);
        add(q[0], q[2], q[3]);
    }
    return mesh;
}

}  // namespace isolab::volume::detail
