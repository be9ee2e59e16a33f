#pragma once
/// @file vtkIsolabIsosurface.h
/// @brief Isolab's MC33 isosurface (libvolume's extractPiece) as a ParaView filter that honours
/// ParaView's pieces: piece p of n asks its input for the z-slab of cube layers that
/// pieceExtent(dims, p, n) gives it plus one ghost slice each side (the gradient normals of its
/// border slices), whatever ghost level is requested downstream, and extracts exactly the triangles
/// of its cube layers. So the pieces of all ranks meet exactly (shared vertices bit for bit, no
/// cracks, no triangle twice) and vtkIsolabMergePieces welds them into the mesh one process makes.
/// Each output vertex on a slice shared with a neighbouring piece carries its global grid edge in the
/// point array `IsolabEdgeKey` (IsolabVtkConvert.h). Ranks beyond the volume's cube layers (more ranks
/// than layers) produce an empty piece.

#include <vtkPolyDataAlgorithm.h>

#include "IsolabParaViewFiltersModule.h"

class ISOLABPARAVIEWFILTERS_EXPORT vtkIsolabIsosurface : public vtkPolyDataAlgorithm {
public:
    static vtkIsolabIsosurface* New();
    vtkTypeMacro(vtkIsolabIsosurface, vtkPolyDataAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;

    /// The iso value, in the scalars' units (HU for CT).
    vtkSetMacro(Level, double);
    vtkGetMacro(Level, double);
    /// Gradient normals (point array Normals).
    vtkSetMacro(ComputeNormals, bool);
    vtkGetMacro(ComputeNormals, bool);
    /// Threads per rank (0: all cores).
    vtkSetMacro(Threads, int);
    vtkGetMacro(Threads, int);

protected:
    vtkIsolabIsosurface();
    int FillInputPortInformation(int port, vtkInformation* info) override;
    int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkIsolabIsosurface(const vtkIsolabIsosurface&) = delete;
    void operator=(const vtkIsolabIsosurface&) = delete;
    double Level = 0;
    bool ComputeNormals = true;
    int Threads = 0;
};
