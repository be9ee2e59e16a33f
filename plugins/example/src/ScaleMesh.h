#pragma once
/// @file ScaleMesh.h
/// @brief example.scale-mesh: scales a mesh file about a centre and writes it (the example plugin's
/// one algorithm). Qt-free, so isolab-cli and the panel run the same code.

#include <memory>

#include "isolab/geom/Math.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Algorithm.h"

namespace isolab::example {

/// The centre of scaling.
enum class ScaleCentre { Centroid, BoundsCentre, Origin };

/// Scales every vertex about @p centre: p' = centre + factor (p - centre). Normals are unchanged
/// (a uniform scale with factor > 0 keeps directions). Returns false when @p progress said stop.
bool scaleMesh(geom::TriangleMesh& mesh, double factor, const geom::Vec3d& centre, plugin::Context* context = nullptr);

/// The centre point of a mesh: the solid's centroid, the bounding-box centre, or the origin.
geom::Vec3d scaleCentre(const geom::TriangleMesh& mesh, ScaleCentre which);

std::unique_ptr<plugin::Algorithm> makeScaleMeshAlgorithm();

}  // namespace isolab::example
