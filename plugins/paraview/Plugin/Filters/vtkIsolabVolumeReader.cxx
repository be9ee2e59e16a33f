#include "vtkIsolabVolumeReader.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <cstring>
#include <filesystem>
#include <optional>

#include "IsolabVtkConvert.h"
#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/VolumeIO.h"

vtkStandardNewMacro(vtkIsolabVolumeReader);

namespace iv = isolab::volume;

/// What is open: a raw layout (read by slabs) or the whole volume in memory.
struct vtkIsolabVolumeReader::Source {
    std::string fileName, seriesUid;
    std::optional<iv::RawVolumeLayout> layout;
    std::optional<iv::Volume> whole;
    iv::Dims dims{0, 0, 0};
    iv::ScalarType type = iv::ScalarType::UInt8;
    iv::VolumeGeometry geometry;
    std::vector<std::string> report;
};

vtkIsolabVolumeReader::vtkIsolabVolumeReader() { SetNumberOfInputPorts(0); }
vtkIsolabVolumeReader::~vtkIsolabVolumeReader() = default;

void vtkIsolabVolumeReader::PrintSelf(ostream& os, vtkIndent indent) {
    Superclass::PrintSelf(os, indent);
    os << indent << "FileName: " << FileName << "\n" << indent << "SeriesUid: " << SeriesUid << "\n";
}

int vtkIsolabVolumeReader::CanReadFile(const char* name) {
    std::error_code ec;
    if (!name) return 0;
    if (std::filesystem::is_directory(name, ec)) return 1;
    return iv::volumeFormatFromPath(name) ? 1 : 0;
}

int vtkIsolabVolumeReader::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector) {
    if (FileName.empty()) {
        vtkErrorMacro("no FileName");
        return 0;
    }
    if (!Opened || Opened->fileName != FileName || Opened->seriesUid != SeriesUid) {
        auto source = std::make_unique<Source>();
        source->fileName = FileName;
        source->seriesUid = SeriesUid;
        if (auto layout = iv::readRawVolumeLayout(FileName)) {
            source->dims = layout->dims;
            source->type = layout->volumeType;
            source->geometry = layout->geometry;
            // The report readVolume would give, from a one-slice read (the geometry is the layout's).
            auto slice = iv::readRawSlab(*layout, 0, 1);
            if (!slice) {
                vtkErrorMacro(<< FileName << ": " << slice.errorText());
                return 0;
            }
            slice->geometry = layout->geometry;
            slice->report.orientationSource = layout->orientationSource;
            slice->report.warnings = layout->warnings;
            source->report = isolab::paraview::geometryReportLines(*slice);
            source->report[0] = "dims " + std::to_string(layout->dims[0]) + " " + std::to_string(layout->dims[1]) + " " + std::to_string(layout->dims[2]) +
                                " (" + iv::scalarTypeName(layout->volumeType) + "), read out of core";
            source->layout = std::move(*layout);
        } else {
            iv::ReadOptions options;
            options.seriesUid = SeriesUid;
            auto loaded = iv::readVolume(FileName, options);
            if (!loaded) {
                vtkErrorMacro(<< loaded.errorText());
                return 0;
            }
            source->dims = loaded->volume.dims();
            source->type = loaded->volume.scalarType();
            source->geometry = loaded->volume.geometry;
            source->report = isolab::paraview::geometryReportLines(loaded->volume);
            source->whole = std::move(loaded->volume);
        }
        Opened = std::move(source);
    }
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    const int extent[6] = {0, static_cast<int>(Opened->dims[0] - 1), 0, static_cast<int>(Opened->dims[1] - 1), 0, static_cast<int>(Opened->dims[2] - 1)};
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    isolab::paraview::setImageGeometry(outInfo, Opened->geometry);
    vtkDataObject::SetPointDataActiveScalarInfo(outInfo, isolab::paraview::vtkTypeOf(Opened->type), 1);
    outInfo->Set(CAN_PRODUCE_SUB_EXTENT(), 1);
    return 1;
}

int vtkIsolabVolumeReader::RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector) {
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    auto* output = vtkImageData::GetData(outInfo);
    if (!Opened || !output) return 0;
    int e[6];
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), e);
    output->SetExtent(e);
    if (e[0] > e[1] || e[2] > e[3] || e[4] > e[5]) return 1;  // an empty request (more ranks than slabs)
    const int64_t nx = e[1] - e[0] + 1, ny = e[3] - e[2] + 1, nz = e[5] - e[4] + 1;
    const std::size_t voxelBytes = iv::bytesPerVoxel(Opened->type);
    if (auto ok = iv::MemoryBudget{}.check(static_cast<uint64_t>(nx * ny * nz), voxelBytes, "the requested extent"); !ok) {
        vtkErrorMacro(<< FileName << ": " << ok.errorText());
        return 0;
    }
    output->AllocateScalars(isolab::paraview::vtkTypeOf(Opened->type), 1);
    auto* scalars = output->GetPointData()->GetScalars();
    scalars->SetName("ImageScalars");
    auto* out = static_cast<std::byte*>(scalars->GetVoidPointer(0));
    const int64_t wx = Opened->dims[0], wy = Opened->dims[1];
    const std::size_t rowBytes = static_cast<std::size_t>(nx) * voxelBytes;
    auto copyRows = [&](const std::byte* slice, int64_t k) {  // slice: a whole slice of the volume
        for (int64_t j = 0; j < ny; ++j)
            std::memcpy(out + ((k * ny + j) * nx) * voxelBytes, slice + ((e[2] + j) * wx + e[0]) * voxelBytes, rowBytes);
    };
    if (Opened->layout) {
        std::vector<std::byte> slice(static_cast<std::size_t>(wx * wy) * voxelBytes);
        std::vector<unsigned char> fileBuffer;
        for (int64_t k = 0; k < nz; ++k) {
            if (auto ok = iv::readRawSlices(*Opened->layout, e[4] + k, 1, slice.data(), fileBuffer); !ok) {
                vtkErrorMacro(<< FileName << ": " << ok.errorText());
                return 0;
            }
            copyRows(slice.data(), k);
        }
    } else {
        const auto* bytes = static_cast<const std::byte*>(Opened->whole->data());
        for (int64_t k = 0; k < nz; ++k) copyRows(bytes + static_cast<std::size_t>((e[4] + k) * wx * wy) * voxelBytes, k);
    }
    isolab::paraview::addGeometryFieldData(output->GetFieldData(), Opened->geometry, Opened->report);
    return 1;
}
