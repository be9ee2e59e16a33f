#pragma once
/// @file PolygonTriangulation.h
/// @brief Polygon meshes (OpenMesh PolyMesh with the Isolab traits) and their triangulation by the
/// three methods of course notes Figure 16.

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "isolab/geom/Mesh.h"
#include "isolab/geom/PolygonSplit.h"

namespace isolab::geom {

/// A polygon mesh with the same traits as Mesh (faces of any size), e.g. read from OFF or OBJ.
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;

/// The triangle mesh of @p poly: triangles are copied, n-gons split by @p method (Figure 16). The
/// centre-vertex method adds one vertex per n-gon (n > 3) at its vertex mean, with the mean normal,
/// colour and texture coordinate. Vertices keep their indices; faces follow in input order;
/// the per-face material is copied to every triangle of the face.
Mesh triangulate(const PolyMesh& poly, PolygonSplit method);

}  // namespace isolab::geom
