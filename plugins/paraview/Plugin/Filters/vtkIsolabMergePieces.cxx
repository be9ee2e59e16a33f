#include "vtkIsolabMergePieces.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <optional>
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
    std::vector<isolab::volume::IsoPiece> pieces;
    std::optional<isolab::volume::IsoPiece> local;
    bool failed = false;  // this rank's piece is unreadable: it still takes part in the collectives below
    if (isolab::paraview::isPiece(input)) {  // else a rank without a piece
        auto piece = isolab::paraview::pieceFromPolyData(input);
        if (!piece) {
            vtkErrorMacro(<< piece.errorText());
            failed = true;
        } else {
            local = std::move(*piece);
        }
    }
    if (failed && (!Controller || Controller->GetNumberOfProcesses() <= 1)) return 0;
    const int ranks = Controller ? Controller->GetNumberOfProcesses() : 1;
    if (ranks > 1) {
        // Every rank sends its piece's bytes, rank 0 merges (collective calls: every rank runs this).
        const std::vector<char> bytes = local ? isolab::paraview::packPiece(*local) : std::vector<char>{};
        const bool root = Controller->GetLocalProcessId() == 0;
        vtkIdType length = static_cast<vtkIdType>(bytes.size());
        std::vector<vtkIdType> lengths(root ? ranks : 0), offsets(root ? ranks : 0);
        if (!Controller->Gather(&length, lengths.data(), 1, 0)) {
            vtkErrorMacro("gathering the pieces' sizes on rank 0 failed");
            return 0;
        }
        std::vector<char> all;
        if (root) {
            vtkIdType total = 0;
            for (int r = 0; r < ranks; ++r) {
                offsets[std::size_t(r)] = total;
                total += lengths[std::size_t(r)];
            }
            all.resize(static_cast<std::size_t>(total));
        }
        if (!Controller->GatherV(bytes.data(), all.data(), length, lengths.data(), offsets.data(), 0)) {
            vtkErrorMacro("gathering the pieces on rank 0 failed");
            return 0;
        }
        // (rank 0's merge then names the piece a failed rank did not send)
        if (!root || failed) return failed ? 0 : 1;
        for (int r = 0; r < ranks; ++r) {
            if (lengths[std::size_t(r)] == 0) continue;
            auto piece = isolab::paraview::unpackPiece(all.data() + offsets[std::size_t(r)], static_cast<std::size_t>(lengths[std::size_t(r)]),
                                                       "the piece of rank " + std::to_string(r));
            if (!piece) {
                vtkErrorMacro(<< piece.errorText());
                return 0;
            }
            pieces.push_back(std::move(*piece));
        }
    } else if (local) {
        pieces.push_back(std::move(*local));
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
