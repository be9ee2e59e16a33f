#include "vtkIsolabMeshReport.h"

#include <vtkDoubleArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkTable.h>
#include <vtkTypeInt64Array.h>

#include "IsolabVtkConvert.h"
#include "isolab/geom/MeshMetrics.h"

vtkStandardNewMacro(vtkIsolabMeshReport);

int vtkIsolabMeshReport::FillInputPortInformation(int, vtkInformation* info) {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    return 1;
}

int vtkIsolabMeshReport::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector) {
    auto* input = vtkPolyData::GetData(inputVector[0]->GetInformationObject(0));
    auto* output = vtkTable::GetData(outputVector->GetInformationObject(0));
    if (!input || !output) return 0;
    auto mesh = isolab::paraview::meshFromPolyData(input);
    if (!mesh) {
        vtkErrorMacro(<< mesh.errorText());
        return 0;
    }
    const auto topology = isolab::geom::analyseTopology(*mesh);
    auto integer = [&](const char* name, long long value) {
        vtkNew<vtkTypeInt64Array> column;
        column->SetName(name);
        column->InsertNextValue(value);
        output->AddColumn(column);
    };
    auto real = [&](const char* name, double value) {
        vtkNew<vtkDoubleArray> column;
        column->SetName(name);
        column->InsertNextValue(value);
        output->AddColumn(column);
    };
    integer("triangles", static_cast<long long>(mesh->triangles.size()));
    integer("vertices", static_cast<long long>(mesh->positions.size()));
    integer("watertight", topology.watertight() ? 1 : 0);
    integer("manifold", topology.manifold() ? 1 : 0);
    integer("boundary_edges", static_cast<long long>(topology.boundaryEdges));
    integer("non_manifold_edges", static_cast<long long>(topology.nonManifoldEdges));
    integer("components", static_cast<long long>(topology.components));
    integer("euler_characteristic", topology.eulerCharacteristic);
    real("area_mm2", isolab::geom::surfaceAreaMm2(*mesh));
    real("volume_mm3", isolab::geom::enclosedVolumeMm3(*mesh));
    return 1;
}
