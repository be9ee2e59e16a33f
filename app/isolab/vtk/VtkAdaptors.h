#pragma once
/// @file VtkAdaptors.h
/// @brief Conversions from Isolab's data types to VTK data objects (copies; VTK never sees the
/// originals). Only app/isolab/vtk and app/isolab/views include VTK.

#include <vtkImageData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <vector>

#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/SliceImage.h"

namespace isolab::app {

/// Name of the point scalars polyDataFromMesh makes of a mesh's vertex colours.
inline constexpr const char* kVertexColoursName = "VertexColoursSrgb";

/// Triangles with float points (LPS mm, as in the mesh) and, when the mesh has them, point normals
/// and point scalars of its vertex colours (kVertexColoursName: 3 unsigned chars per point, the
/// 8-bit sRGB encoding of the linear colours, for a mapper in direct-scalars colour mode).
/// Corner normals (creases) become extra points after the mesh's own: a copy of a crease vertex per
/// distinct corner normal (with the vertex's colour), so VTK shades the crease sharp.
vtkSmartPointer<vtkPolyData> polyDataFromMesh(const geom::TriangleMesh& mesh);

/// A slice as a 2-D image in screen millimetres: x to the right, y up, z = 0; spacing pixelSizeMm,
/// origin (0, 0, 0) at the centre of the bottom-left pixel. Row 0 of the SliceImage (the top of the
/// screen) becomes the highest y. One float component, NaN kept (outside the volume).
vtkSmartPointer<vtkImageData> imageDataFromSlice(const volume::SliceImage& slice);

/// Polylines (each a list of 3-D points) as vtkPolyData lines; polylines with fewer than 2 points
/// are skipped.
vtkSmartPointer<vtkPolyData> polyDataFromPolylines(const std::vector<std::vector<std::array<double, 3>>>& polylines);

/// A vtkPolyData's triangles back as a TriangleMesh (points as float LPS mm; polygons with more than
/// three corners are fanned; normals copied when present; point scalars, such as 8-bit vertex
/// colours, are not read back). For VTK filter output (smoothing, decimation).
geom::TriangleMesh meshFromPolyData(vtkPolyData* polyData);

}  // namespace isolab::app
