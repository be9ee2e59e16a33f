#pragma once
/// @file vtkIsolabMeshReport.h
/// @brief Isolab's mesh report (libgeom's MeshMetrics) of a triangle mesh as a one-row table:
/// triangles, vertices, watertight, manifold, boundary and non-manifold edges, components, Euler
/// characteristic, area (mm²) and enclosed volume (mm³), the numbers `isolab-cli iso` prints. Under
/// MPI it reports the data of its own rank: put it after Isolab Merge Pieces for the whole mesh.

#include <vtkTableAlgorithm.h>

#include "IsolabParaViewFiltersModule.h"

class ISOLABPARAVIEWFILTERS_EXPORT vtkIsolabMeshReport : public vtkTableAlgorithm {
public:
    static vtkIsolabMeshReport* New();
    vtkTypeMacro(vtkIsolabMeshReport, vtkTableAlgorithm);

protected:
    vtkIsolabMeshReport() = default;
    int FillInputPortInformation(int port, vtkInformation* info) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkIsolabMeshReport(const vtkIsolabMeshReport&) = delete;
    void operator=(const vtkIsolabMeshReport&) = delete;
};
