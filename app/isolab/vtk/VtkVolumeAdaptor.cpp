#include "VtkVolumeAdaptor.h"

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkType.h>

#include "isolab/volume/RegularGrid.h"

namespace isolab::app {

namespace {

int vtkTypeOf(volume::ScalarType type) {
    switch (type) {
    case volume::ScalarType::UInt8: return VTK_UNSIGNED_CHAR;
    case volume::ScalarType::Int16: return VTK_SHORT;
    case volume::ScalarType::UInt16: return VTK_UNSIGNED_SHORT;
    case volume::ScalarType::Int32: return VTK_INT;
    case volume::ScalarType::Float32: return VTK_FLOAT;
    case volume::ScalarType::Float64: return VTK_DOUBLE;
    }
    return VTK_SHORT;
}

}  // namespace

Result<VtkVolumeImage> vtkImageFromVolume(std::shared_ptr<const volume::Volume> volume) {
    using R = Result<VtkVolumeImage>;
    if (!volume || volume->empty()) return R::failure("no voxels to render");
    VtkVolumeImage out;
    const volume::RegularGridPlan plan = volume::regularGridPlan(*volume);
    out.gridDescription = plan.description;
    if (plan.resample) {
        auto regular = volume::resampleOntoRegularGrid(*volume);
        if (!regular) return R::failure("volume rendering: " + regular.errorText());
        out.voxels = std::make_shared<const volume::Volume>(std::move(*regular));
        out.resampled = true;
    } else {
        out.voxels = std::move(volume);
    }
    const volume::Volume& v = *out.voxels;
    const auto& g = v.geometry;
    out.image = vtkSmartPointer<vtkImageData>::New();
    out.image->SetDimensions(static_cast<int>(v.dims()[0]), static_cast<int>(v.dims()[1]), static_cast<int>(v.dims()[2]));
    out.image->SetSpacing(g.spacingMm[0], g.spacingMm[1], g.spacingMm[2]);
    out.image->SetOrigin(0, 0, 0);
    vtkSmartPointer<vtkDataArray> scalars;
    scalars.TakeReference(vtkDataArray::CreateDataArray(vtkTypeOf(v.scalarType())));
    scalars->SetName("Voxels");
    scalars->SetNumberOfComponents(1);
    // save = 1: VTK never frees the voxels; out.voxels owns them.
    scalars->SetVoidArray(const_cast<void*>(v.data()), static_cast<vtkIdType>(v.voxelCount()), 1);
    out.image->GetPointData()->SetScalars(scalars);

    out.patientFromImage = vtkSmartPointer<vtkMatrix4x4>::New();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) out.patientFromImage->SetElement(r, c, g.direction(r, c));
        out.patientFromImage->SetElement(r, 3, g.originMm[r]);
    }
    return out;
}

}  // namespace isolab::app
