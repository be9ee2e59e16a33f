#include "VtkAdaptors.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>

#include "isolab/geom/Srgb.h"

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
    if (mesh.hasNormals() && mesh.hasCornerNormals()) {
        // Creases (cap rims, box edges): VTK shades with point normals, so each corner whose normal
        // differs from its vertex's gets a copy of the vertex with that normal (appended; the first
        // #V points stay the mesh's vertices).
        geom::TriangleMesh split = mesh;
        split.cornerNormals.clear();
        const bool colours = mesh.hasColours();
        std::vector<std::vector<std::pair<std::array<float, 3>, std::uint32_t>>> copies(mesh.positions.size());
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
            for (std::size_t c = 0; c < 3; ++c) {
                const std::uint32_t v = mesh.triangles[t][c];
                const auto& n = mesh.cornerNormals[t][c];
                if (n == mesh.normals[v]) continue;
                auto& list = copies[v];
                auto it = std::find_if(list.begin(), list.end(), [&](const auto& e) { return e.first == n; });
                if (it == list.end()) {
                    list.emplace_back(n, static_cast<std::uint32_t>(split.positions.size()));
                    split.positions.push_back(mesh.positions[v]);
                    split.normals.push_back(n);
                    if (colours) split.colours.push_back(mesh.colours[v]);
                    it = list.end() - 1;
                }
                split.triangles[t][c] = it->second;
            }
        return polyDataFromMesh(split);
    }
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
    if (mesh.hasColours()) {
        // VTK draws colour bytes as they are (no transfer function): the sRGB encoding of the
        // linear colours is what the screen should show.
        auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
        colours->SetName(kVertexColoursName);
        colours->SetNumberOfComponents(3);
        colours->SetNumberOfTuples(static_cast<vtkIdType>(mesh.colours.size()));
        unsigned char* rgb = colours->GetPointer(0);
        for (std::size_t i = 0; i < mesh.colours.size(); ++i) {
            const auto bytes = geom::srgbBytesFromLinear(mesh.colours[i]);
            std::copy(bytes.begin(), bytes.end(), rgb + 3 * i);
        }
        polyData->GetPointData()->SetScalars(colours);
    }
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

    if (!slice.rgb.empty()) {
        // Colour slices: R, G, B bytes, shown without a lookup table (window/level per channel).
        ISOLAB_CHECK(slice.rgb.size() >= 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
        auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
        colours->SetName("rgb");
        colours->SetNumberOfComponents(3);
        colours->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
        unsigned char* rgb = colours->GetPointer(0);
        const auto row = 3 * static_cast<std::size_t>(width);
        for (int y = 0; y < height; ++y)
            std::memcpy(rgb + static_cast<std::size_t>(height - 1 - y) * row, slice.rgb.data() + static_cast<std::size_t>(y) * row, row);
        image->GetPointData()->SetScalars(colours);
        return image;
    }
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

vtkSmartPointer<vtkPolyData> polyDataFromPolylines(const std::vector<std::vector<std::array<double, 3>>>& polylines) {
    auto polyData = vtkSmartPointer<vtkPolyData>::New();
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    for (const auto& line : polylines) {
        if (line.size() < 2) continue;
        lines->InsertNextCell(static_cast<vtkIdType>(line.size()));
        for (const auto& p : line) lines->InsertCellPoint(points->InsertNextPoint(p[0], p[1], p[2]));
    }
    polyData->SetPoints(points);
    polyData->SetLines(lines);
    return polyData;
}

geom::TriangleMesh meshFromPolyData(vtkPolyData* polyData) {
    geom::TriangleMesh mesh;
    if (!polyData || !polyData->GetPoints()) return mesh;
    const vtkIdType n = polyData->GetNumberOfPoints();
    mesh.positions.resize(static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i) {
        double p[3];
        polyData->GetPoint(i, p);
        mesh.positions[static_cast<std::size_t>(i)] = {float(p[0]), float(p[1]), float(p[2])};
    }
    if (auto* normals = polyData->GetPointData()->GetNormals(); normals && normals->GetNumberOfTuples() == n) {
        mesh.normals.resize(static_cast<std::size_t>(n));
        for (vtkIdType i = 0; i < n; ++i) {
            double v[3];
            normals->GetTuple(i, v);
            mesh.normals[static_cast<std::size_t>(i)] = {float(v[0]), float(v[1]), float(v[2])};
        }
    }
    auto* polys = polyData->GetPolys();
    if (!polys) return mesh;
    vtkIdType count = 0;
    const vtkIdType* ids = nullptr;
    for (polys->InitTraversal(); polys->GetNextCell(count, ids);)
        for (vtkIdType c = 2; c < count; ++c)
            mesh.triangles.push_back({static_cast<uint32_t>(ids[0]), static_cast<uint32_t>(ids[c - 1]), static_cast<uint32_t>(ids[c])});
    return mesh;
}

}  // namespace isolab::app
