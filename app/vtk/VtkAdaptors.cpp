#include "VtkAdaptors.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include <algorithm>
#include <cstring>

namespace isolab::app {

namespace {

vtkSmartPointer<vtkFloatArray> floatTriples(const std::vector<std::array<float, 3>>& values, const char* name) {
    auto array = vtkSmartPointer<vtkFloatArray>::New();
    array->SetName(name);
    array->SetNumberOfComponents(3);
    array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
    if (!values.empty()) std::memcpy(array->GetPointer(0), values.data(), values.size() * sizeof(values[0]));
    return array;
}

}  // namespace

vtkSmartPointer<vtkPolyData> polyDataFromMesh(const geom::TriangleMesh& mesh) {
    auto polyData = vtkSmartPointer<vtkPolyData>::New();

    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetData(floatTriples(mesh.positions, "PositionsLpsMm"));
    polyData->SetPoints(points);

    const auto triangleCount = static_cast<vtkIdType>(mesh.triangles.size());
    auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
    offsets->SetNumberOfValues(triangleCount + 1);
    auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
    connectivity->SetNumberOfValues(triangleCount * 3);
    for (vtkIdType t = 0; t < triangleCount; ++t) {
        offsets->SetValue(t, 3 * t);
        const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
        for (int c = 0; c < 3; ++c) connectivity->SetValue(3 * t + c, static_cast<vtkIdType>(tri[static_cast<std::size_t>(c)]));
    }
    offsets->SetValue(triangleCount, 3 * triangleCount);
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->SetData(offsets.Get(), connectivity.Get());
    polyData->SetPolys(cells);

    if (mesh.hasNormals()) polyData->GetPointData()->SetNormals(floatTriples(mesh.normals, "Normals"));
    return polyData;
}

vtkSmartPointer<vtkImageData> imageDataFromSlice(const volume::SliceImage& slice) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    const int width = std::max(0, slice.width);
    const int height = std::max(0, slice.height);
    ISOLAB_CHECK(slice.values.size() >= static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    image->SetDimensions(width, height, 1);
    image->SetSpacing(slice.pixelSizeMm, slice.pixelSizeMm, 1.0);
    image->SetOrigin(0, 0, 0);

    auto scalars = vtkSmartPointer<vtkFloatArray>::New();
    scalars->SetName("values");
    scalars->SetNumberOfComponents(1);
    scalars->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
    float* out = scalars->GetPointer(0);
    const auto rowBytes = static_cast<std::size_t>(width) * sizeof(float);
    // VTK's y goes up, the slice's rows go down the screen.
    for (int y = 0; y < height; ++y)
        std::memcpy(out + static_cast<std::size_t>(height - 1 - y) * width,
                    slice.values.data() + static_cast<std::size_t>(y) * width, rowBytes);
    image->GetPointData()->SetScalars(scalars);
    return image;
}

}  // namespace isolab::app
