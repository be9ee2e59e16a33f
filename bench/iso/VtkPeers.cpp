#include "VtkPeers.h"

#include <chrono>

#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkMarchingCubes.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkShortArray.h>

namespace {

template <class Filter>
VtkResult run(const VtkRun& r) {
    vtkSMPTools::Initialize(r.threads);
    vtkNew<vtkShortArray> scalars;
    // save = 1: VTK never frees the caller's voxels.
    scalars->SetArray(const_cast<int16_t*>(r.voxels), vtkIdType(r.dims[0]) * r.dims[1] * r.dims[2], 1);
    scalars->SetName("values");
    vtkNew<vtkImageData> image;
    image->SetDimensions(r.dims[0], r.dims[1], r.dims[2]);
    image->SetSpacing(r.spacing[0], r.spacing[1], r.spacing[2]);
    image->SetOrigin(r.origin[0], r.origin[1], r.origin[2]);
    image->GetPointData()->SetScalars(scalars);
    vtkNew<Filter> filter;
    filter->SetInputData(image);
    filter->SetValue(0, r.level);
    filter->ComputeNormalsOn();
    filter->ComputeGradientsOff();
    filter->ComputeScalarsOff();
    if (r.beforeUpdate) r.beforeUpdate();
    const auto t0 = std::chrono::steady_clock::now();
    filter->Update();
    VtkResult out;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    vtkPolyData* poly = filter->GetOutput();
    out.triangles = static_cast<long>(poly->GetNumberOfPolys());
    out.vertices = static_cast<long>(poly->GetNumberOfPoints());
    out.outputBytes = double(poly->GetActualMemorySize()) * 1024.0;
    return out;
}

}  // namespace

VtkResult runVtkFilter(const VtkRun& r) { return r.flyingEdges ? run<vtkFlyingEdges3D>(r) : run<vtkMarchingCubes>(r); }

const char* vtkSmpBackend() { return vtkSMPTools::GetBackend(); }
