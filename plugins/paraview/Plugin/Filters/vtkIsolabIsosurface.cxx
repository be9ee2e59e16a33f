#include "vtkIsolabIsosurface.h"

#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>

#include "IsolabVtkConvert.h"
#include "isolab/volume/IsoPieces.h"

vtkStandardNewMacro(vtkIsolabIsosurface);

namespace iv = isolab::volume;

namespace {

iv::Dims dimsOf(const int e[6]) { return {e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1}; }

/// The piece this request asks for as an Isolab piece, or nullopt when the rank has none (more
/// ranks than cube layers: the first `layers` ranks take one layer each).
std::optional<std::pair<int64_t, int64_t>> isolabPiece(const iv::Dims& dims, int piece, int pieces) {
    const int64_t layers = dims[2] - 1;
    const int64_t count = std::min<int64_t>(pieces, layers);
    if (count < 1 || piece >= count) return std::nullopt;
    return std::pair<int64_t, int64_t>{piece, count};
}

}  // namespace

vtkIsolabIsosurface::vtkIsolabIsosurface() = default;

void vtkIsolabIsosurface::PrintSelf(ostream& os, vtkIndent indent) {
    Superclass::PrintSelf(os, indent);
    os << indent << "Level: " << Level << "\n" << indent << "ComputeNormals: " << ComputeNormals << "\n";
}

int vtkIsolabIsosurface::FillInputPortInformation(int, vtkInformation* info) {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    return 1;
}

int vtkIsolabIsosurface::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector) {
    outputVector->GetInformationObject(0)->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
    return 1;
}

int vtkIsolabIsosurface::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector) {
    vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    const int piece = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
    const int pieces = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
    int whole[6];
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    const auto dims = dimsOf(whole);
    int request[6] = {0, -1, 0, -1, 0, -1};  // nothing, for a rank without a piece
    if (auto p = isolabPiece(dims, piece, pieces)) {
        auto extent = iv::pieceExtent(dims, p->first, p->second);
        if (extent) {
            // The cube layers' slices firstLayer..endLayer and a ghost slice each side.
            const int64_t first = std::max<int64_t>(extent->firstLayer - 1, 0), last = std::min<int64_t>(extent->endLayer + 1, dims[2] - 1);
            const int r[6] = {whole[0], whole[1], whole[2], whole[3], whole[4] + static_cast<int>(first), whole[4] + static_cast<int>(last)};
            std::copy(r, r + 6, request);
        }
    }
    // The slab as an extent, not as a piece: ParaView's pipeline turns a piece request for image data
    // into an extent of its own (split along any axis, its ghost layers), so the input is asked for
    // piece 0 of 1 without ghost levels and the extent is the one thing that narrows it.
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), request, 6);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::EXACT_EXTENT(), 1);
    return 1;
}

int vtkIsolabIsosurface::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector) {
    vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    auto* input = vtkImageData::GetData(inInfo);
    auto* output = vtkPolyData::GetData(outInfo);
    if (!input || !output) return 0;
    int whole[6];
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    const auto dims = dimsOf(whole);
    const auto p = isolabPiece(dims, outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()),
                               outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()));
    if (!p) return 1;  // this rank has no cube layer: an empty piece
    auto geometry = isolab::paraview::wholeGeometryOf(input, whole);
    if (!geometry) {
        vtkErrorMacro(<< geometry.errorText());
        return 0;
    }
    iv::IsoOptions options;
    options.level = Level;
    options.normals = ComputeNormals;
    options.threads = Threads;
    auto held = isolab::paraview::heldSlicesOf(input, whole);
    if (!held) {
        vtkErrorMacro(<< held.errorText());
        return 0;
    }
    auto piece = iv::extractPiece(held->data, held->type, held->firstSlice, held->sliceCount, *geometry, dims, options, p->first, p->second);
    if (!piece) {
        vtkErrorMacro(<< piece.errorText());
        return 0;
    }
    isolab::paraview::pieceToPolyData(*piece, output);
    return 1;
}
