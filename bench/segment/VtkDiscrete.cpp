// The VTK peer of bench_segment: vtkDiscreteFlyingEdges3D on the label map (built as C++17).
#include <chrono>
#include <cstdint>

#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkUnsignedShortArray.h>

/// Seconds and triangles of vtkDiscreteFlyingEdges3D extracting @p labels (values 1..count) on @p threads.
void vtkDiscreteSurfaces(const uint16_t* voxels, const int dims[3], const double spacing[3], int count, int threads, double& seconds,
                         long& triangles) {
    vtkSMPTools::Initialize(threads);
    vtkNew<vtkUnsignedShortArray> scalars;
    scalars->SetArray(const_cast<uint16_t*>(voxels), vtkIdType(dims[0]) * dims[1] * dims[2], 1);
    vtkNew<vtkImageData> image;
    image->SetDimensions(dims[0], dims[1], dims[2]);
    image->SetSpacing(spacing[0], spacing[1], spacing[2]);
    image->GetPointData()->SetScalars(scalars);
    vtkNew<vtkDiscreteFlyingEdges3D> filter;
    filter->SetInputData(image);
    filter->GenerateValues(count, 1, count);
    filter->ComputeNormalsOff();
    filter->ComputeGradientsOff();
    filter->ComputeScalarsOn();
    const auto t0 = std::chrono::steady_clock::now();
    filter->Update();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    triangles = static_cast<long>(filter->GetOutput()->GetNumberOfPolys());
}
