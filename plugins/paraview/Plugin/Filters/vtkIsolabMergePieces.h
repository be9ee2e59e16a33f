#pragma once
/// @file vtkIsolabMergePieces.h
/// @brief Gathers the isosurface pieces of every rank (vtkIsolabIsosurface's output) on rank 0 and
/// welds them with libvolume's mergePieces by their global edge keys: the result is the mesh one
/// process makes (the same vertices bit for bit, the same triangles, watertight where it is closed).
/// Rank 0 holds the merged mesh, the other ranks an empty one. Pieces that do not belong together
/// (another level, another volume) are refused with mergePieces' message.

#include <vtkPolyDataAlgorithm.h>

#include "IsolabParaViewFiltersModule.h"

class vtkMultiProcessController;

class ISOLABPARAVIEWFILTERS_EXPORT vtkIsolabMergePieces : public vtkPolyDataAlgorithm {
public:
    static vtkIsolabMergePieces* New();
    vtkTypeMacro(vtkIsolabMergePieces, vtkPolyDataAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;
    /// The ranks to gather from (default: the global controller; none: this process only).
    void SetController(vtkMultiProcessController* controller);

protected:
    vtkIsolabMergePieces();
    ~vtkIsolabMergePieces() override;
    int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkIsolabMergePieces(const vtkIsolabMergePieces&) = delete;
    void operator=(const vtkIsolabMergePieces&) = delete;
    vtkMultiProcessController* Controller = nullptr;
};
