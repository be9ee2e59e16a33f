#include "vtkIsolabMergePieces.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <vector>

#include "IsolabVtkConvert.h"
#include "isolab/volume/IsoPieces.h"

vtkStandardNewMacro(vtkIsolabMergePieces);
vtkCxxSetObjectMacro(vtkIsolabMergePieces, Controller, vtkMultiProcessController);

vtkIsolabMergePieces::vtkIsolabMergePieces() { SetController(vtkMultiProcessController::GetGlobalController()); }
vtkIsolabMergePieces::~vtkIsolabMergePieces() { SetController(nullptr); }

void vtkIsolabMergePieces::PrintSelf(ostream& os, vtkIndent indent) { Superclass::PrintSelf(os, indent); }

int vtkIsolabMergePieces::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector) {
    outputVector->GetInformationObject(0)->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
    return 1;
}

int vtkIsolabMergePieces::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector) {
    auto* input = vtkPolyData::GetData(inputVector[0]->GetInformationObject(0));
    auto* output = vtkPolyData::GetData(outputVector->GetInformationObject(0));
    if (!input || !output) return 0;
    std::vector<vtkSmartPointer<vtkDataObject>> gathered;
    const int ranks = Controller ? Controller->GetNumberOfProcesses() : 1;
    if (ranks > 1) {
        // Every rank sends, rank 0 merges (a collective call: every rank runs this filter).
        vtkNew<vtkPolyData> local;
        local->ShallowCopy(input);
        if (!Controller->Gather(local, gathered, 0)) {
            vtkErrorMacro("gathering the pieces on rank 0 failed");
            return 0;
        }
        if (Controller->GetLocalProcessId() != 0) return 1;
    } else {
        gathered.emplace_back(input);
    }
    std::vector<isolab::volume::IsoPiece> pieces;
    for (auto& object : gathered) {
        auto* data = vtkPolyData::SafeDownCast(object);
        if (!isolab::paraview::isPiece(data)) continue;  // a rank without a piece
        auto piece = isolab::paraview::pieceFromPolyData(data);
        if (!piece) {
            vtkErrorMacro(<< piece.errorText());
            return 0;
        }
        pieces.push_back(std::move(*piece));
    }
    if (pieces.empty()) {
        vtkErrorMacro("no isosurface pieces to merge (the input is not vtkIsolabIsosurface's output)");
        return 0;
    }
    auto merged = isolab::volume::mergePieces(std::move(pieces));
    if (!merged) {
        vtkErrorMacro(<< merged.errorText());
        return 0;
    }
    isolab::paraview::meshToPolyData(*merged, output);
    return 1;
}
