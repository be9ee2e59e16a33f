// NIfTI, NRRD and MetaImage through ITK's ImageIO objects. The header is read first and checked
// (dims, spacing, size against the memory budget, size against the file) before anything is
// allocated; the pixels are then read straight into the Volume's buffer.
#include "io/ItkImageIO.h"

#include "io/NiftiFile.h"
#include "io/FileNames.h"
#include "isolab/volume/RawVolumeFile.h"

#include <itkImageIOBase.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>
#include <fstream>
#include <random>
#include <system_error>

namespace isolab::volume::detail {
namespace fs = std::filesystem;

namespace {

itk::ImageIOBase::Pointer makeIo(VolumeFormat format) {
    switch (format) {
    case VolumeFormat::Nifti: return itk::NiftiImageIO::New().GetPointer();
    case VolumeFormat::Nrrd: return itk::NrrdImageIO::New().GetPointer();
    case VolumeFormat::MetaImage: return itk::MetaImageIO::New().GetPointer();
    case VolumeFormat::DicomSeries: break;
    }
    return nullptr;
}


/// ITK's messages carry file and line of ITK's source; keep only the description.
std::string describe(const itk::ExceptionObject& e) {
    // ITK's descriptions run over several lines ("ITK ERROR: NrrdImageIO(0x...): Read: ..." and the
    // reader's own trace); keep the first and the last meaningful line, on one line.
    std::vector<std::string> lines;
    std::string all = e.GetDescription(), line;
    for (std::size_t start = 0; start <= all.size();) {
        const auto end = std::min(all.find('\n', start), all.size());
        line = all.substr(start, end - start);
        if (const auto p = line.find("): "); line.rfind("ITK ERROR: ", 0) == 0 && p != std::string::npos) line = line.substr(p + 3);
        while (!line.empty() && (line.back() == ' ' || line.back() == ':' || line.back() == '\r')) line.pop_back();
        if (!line.empty()) lines.push_back(line);
        start = end + 1;
    }
    if (lines.empty()) return "ITK could not read it";
    return lines.size() == 1 ? lines[0] : lines.front() + ": " + lines.back();
}

Result<ScalarType> scalarTypeFromItk(itk::IOComponentEnum c) {
    using C = itk::IOComponentEnum;
    switch (c) {
    case C::UCHAR: return ScalarType::UInt8;
    case C::SHORT: return ScalarType::Int16;
    case C::USHORT: return ScalarType::UInt16;
    case C::INT: return ScalarType::Int32;
    case C::FLOAT: return ScalarType::Float32;
    case C::DOUBLE: return ScalarType::Float64;
    default: break;
    }
    return Result<ScalarType>::failure(std::string("voxel type ") + itk::ImageIOBase::GetComponentTypeAsString(c) +
                                       " is not supported (uint8, int16, uint16, int32, float32, float64 are)");
}

itk::IOComponentEnum itkFromScalarType(ScalarType t) {
    using C = itk::IOComponentEnum;
    switch (t) {
    case ScalarType::UInt8: return C::UCHAR;
    case ScalarType::Int16: return C::SHORT;
    case ScalarType::UInt16: return C::USHORT;
    case ScalarType::Int32: return C::INT;
    case ScalarType::Float32: return C::FLOAT;
    case ScalarType::Float64: return C::DOUBLE;
    }
    return C::UCHAR;
}

void trim(std::string& s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.erase(0, 1);
}

/// MetaImage with its voxels in the same file (.mha, ElementDataFile = LOCAL): the bytes after the
/// header must hold the voxels (or CompressedDataSize bytes). metaio would read short and go on.
Status checkMetaImageLocalData(const fs::path& path, uint64_t pixelBytes) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    uint64_t compressedSize = 0;
    bool compressed = false;
    while (std::getline(in, line)) {
        const auto eq = line.find('=');
        if (eq == std::string::npos) continue;
        std::string key = line.substr(0, eq), value = line.substr(eq + 1);
        trim(key);
        trim(value);
        if (key == "CompressedData") compressed = value == "True" || value == "true";
        if (key == "CompressedDataSize") compressedSize = std::strtoull(value.c_str(), nullptr, 10);
        if (key == "ElementDataFile") {
            if (value != "LOCAL" && value != "Local" && value != "local") return Ok{};
            const auto start = static_cast<uint64_t>(in.tellg());
            std::error_code ec;
            const uint64_t size = fs::file_size(path, ec);
            if (ec) return Ok{};
            const uint64_t need = compressed ? compressedSize : pixelBytes;
            if (size < start + need)
                return Status::failure("truncated: the header promises " + formatBytes(need) + (compressed ? " of compressed voxels" : " of voxels") +
                                           " but the file holds " + formatBytes(size - std::min(size, start)),
                                       path.string());
            return Ok{};
        }
    }
    return Ok{};
}

/// Detached data files (.mhd → .raw, .nhdr → .raw) must exist and be large enough when raw.
Status checkDetachedData(const fs::path& path, itk::ImageIOBase* io, uint64_t pixelBytes) {
    (void)io;
    const std::string name = lowerName(path);
    if (!endsWith(name, ".mhd")) return Ok{};
    std::ifstream in(path);
    std::string line, dataFile;
    bool compressed = false;
    while (std::getline(in, line)) {
        auto eq = line.find('=');
        if (eq == std::string::npos) continue;
        std::string key = line.substr(0, eq), value = line.substr(eq + 1);
        trim(key);
        trim(value);
        if (key == "ElementDataFile") dataFile = value;
        if (key == "CompressedData" && (value == "True" || value == "true")) compressed = true;
    }
    if (dataFile.empty() || dataFile == "LOCAL" || dataFile == "Local" || dataFile == "local" || compressed) return Ok{};
    if (dataFile.find(' ') != std::string::npos || dataFile.find('%') != std::string::npos || dataFile == "LIST") return Ok{};
    const fs::path data = path.parent_path() / dataFile;
    std::error_code ec;
    if (!fs::exists(data, ec)) return Status::failure("its data file " + data.string() + " does not exist", path.string());
    const auto size = fs::file_size(data, ec);
    if (!ec && size < pixelBytes)
        return Status::failure("truncated: data file " + data.filename().string() + " has " + formatBytes(size) + ", the header needs " + formatBytes(pixelBytes), path.string());
    return Ok{};
}

}  // namespace

/// A raw NRRD or MetaImage read whole through the streamed reader's layout (the same bytes and
/// geometry as the streamed path). With onlyFourD, nullopt-like failure unless the file has several volumes.
Result<Volume> readViaRawLayout(const fs::path& path, const ReadOptions& options, bool onlyFourD) {
    auto layout = readRawVolumeLayout(path, options.volumeIndex);
    if (!layout) return Result<Volume>::failureFrom(layout);
    if (onlyFourD && layout->volumeCount <= 1) return Result<Volume>::failure("not a 4-D raw file", path.string());
    if (auto ok = options.budget.check(static_cast<uint64_t>(layout->sliceVoxels()) * static_cast<uint64_t>(layout->dims[2]),
                                       bytesPerVoxel(layout->volumeType),
                                       "dims " + std::to_string(layout->dims[0]) + "x" + std::to_string(layout->dims[1]) + "x" +
                                           std::to_string(layout->dims[2]) + " " + scalarTypeName(layout->volumeType));
        !ok)
        return Result<Volume>::failure(ok.errorText(), path.string());
    auto volume = readRawSlab(*layout, 0, layout->dims[2], options.budget);
    if (!volume) return volume;
    volume->geometry = layout->geometry;
    volume->report.volumeCount = layout->volumeCount;
    volume->report.volumeIndex = layout->volumeIndex;
    volume->report.orientationSource = layout->orientationSource;
    volume->report.warnings = layout->warnings;
    return volume;
}

Result<Volume> readItkImage(const fs::path& path, VolumeFormat format, const ReadOptions& options) {
    const std::string where = path.string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return Result<Volume>::failure(fs::exists(path, ec) ? "not a regular file" : "no such file", where);
    if (fs::file_size(path, ec) == 0) return Result<Volume>::failure("empty file", where);

    // NIfTI and Analyze: our own reader, as the standard says (io/NiftiFile.h); ITK 5.2 prefers the
    // qform and drops an sform's shear.
    if (format == VolumeFormat::Nifti) return readNiftiVolume(path, options);

    itk::ImageIOBase::Pointer io = makeIo(format);
    const char* formatName = volumeFormatName(format);
    try {
        if (!io->CanReadFile(path.c_str()))
            return Result<Volume>::failure(std::string("not a readable ") + formatName + " file (bad or unsupported header)", where);
        io->SetFileName(path.c_str());
        io->ReadImageInformation();
    } catch (const itk::ExceptionObject& e) {
        // ITK 5.2 refuses 4-D NRRD whose 4th axis is a domain axis (kinds: ... time); raw ones we read ourselves.
        if (format == VolumeFormat::Nrrd) {
            if (auto header = readNrrdGeometry(path, 0); header && header->volumeCount == 1 && header->dims[2] == 1) {
                // ITK 5.2 refuses 2-D NRRD images placed in 3-D space (2 axes, 3-component directions).
                auto raw = readViaRawLayout(path, options, false);
                if (raw) return raw;
                return Result<Volume>::failure("2-D NRRD placed in 3-D space that ITK cannot decode (" + describe(e) +
                                                   ") and that cannot be read directly: " + raw.diagnostics().front().message,
                                               where);
            } else if (header && header->volumeCount > 1) {
                if (auto chosen = readNrrdGeometry(path, options.volumeIndex); !chosen) return Result<Volume>::failureFrom(chosen);
                auto raw = readViaRawLayout(path, options, false);
                if (raw) return raw;
                return Result<Volume>::failure("4-D NRRD that ITK cannot decode (" + describe(e) + ") and that cannot be read directly: " +
                                                   raw.diagnostics().front().message,
                                               where);
            }
        }
        return Result<Volume>::failure(std::string("invalid ") + formatName + " header: " + describe(e), where);
    } catch (const std::exception& e) {
        return Result<Volume>::failure(std::string("invalid ") + formatName + " header: " + e.what(), where);
    }

    // NRRD geometry comes from our own reading of the header (teem's formulas; ITK 5.2's NrrdImageIO
    // mirrors left-anterior-superior files left-right: it negates x instead of y).
    std::optional<RawVolumeLayout> nrrd;
    if (format == VolumeFormat::Nrrd && io->GetNumberOfDimensions() + (io->GetNumberOfComponents() > 1 ? 1 : 0) >= 2) {
        auto parsed = readNrrdGeometry(path, options.volumeIndex);
        if (!parsed) return Result<Volume>::failureFrom(parsed);
        nrrd = *parsed;
        // A 4-D raw NRRD is read as the streamed path reads it (ITK makes its 4th axis components).
        if (nrrd->volumeCount > 1)
            if (auto raw = readViaRawLayout(path, options, true)) return raw;
    }

    unsigned nd = io->GetNumberOfDimensions();
    // 4-D: ITK gives a 4th dimension (MetaImage) or, for NRRD with a "list" 4th axis, components.
    int64_t volumes = 1;
    bool componentVolumes = false;
    if (nd >= 4) {
        for (unsigned d = 3; d < nd; ++d) volumes *= static_cast<int64_t>(io->GetDimensions(d));
    } else if (nrrd && nrrd->volumeCount > 1 && io->GetNumberOfComponents() == static_cast<unsigned>(nrrd->volumeCount)) {
        volumes = nrrd->volumeCount;
        componentVolumes = true;
    }
    if (nd < 2) return Result<Volume>::failure("has " + std::to_string(nd) + " dimension(s); a volume needs 2 or 3", where);
    if (!componentVolumes && io->GetNumberOfComponents() != 1)
        return Result<Volume>::failure("has " + std::to_string(io->GetNumberOfComponents()) + " components per voxel; only scalar volumes are supported", where);
    int64_t volumeIndex = 0;
    if (options.volumeIndex < 0 && volumes > 1)
        return Result<Volume>::failure(std::to_string(componentVolumes ? 4 : nd) + "-D image with " + std::to_string(volumes) +
                                           " volumes (only 3-D volumes are read): choose one (isolab-cli --volume N, N from 0 to " + std::to_string(volumes - 1) + ")",
                                       where);
    if (options.volumeIndex >= volumes)
        return Result<Volume>::failure("volume " + std::to_string(options.volumeIndex) + " does not exist: the file has " + std::to_string(volumes) +
                                           (volumes == 1 ? " volume (index 0)" : " volumes (0 to " + std::to_string(volumes - 1) + ")"),
                                       where);
    volumeIndex = std::max(options.volumeIndex, 0);
    auto type = scalarTypeFromItk(io->GetComponentType());
    if (!type) return Result<Volume>::failure(type.errorText(), where);

    Dims dims{1, 1, 1};
    std::array<double, 3> spacing{1, 1, 1};
    Vec3d origin;
    Mat3d direction;
    for (unsigned d = 0; d < std::min(nd, 3u); ++d) {
        dims[d] = static_cast<int64_t>(io->GetDimensions(d));
        spacing[d] = io->GetSpacing(d);
        origin[static_cast<int>(d)] = io->GetOrigin(d);
        const auto dir = io->GetDirection(d);
        for (unsigned r = 0; r < std::min<std::size_t>(dir.size(), 3); ++r) direction(static_cast<int>(r), static_cast<int>(d)) = dir[r];
    }
    if (nd == 2) direction.setColumn(2, geom::cross(direction.column(0), direction.column(1)));
    if (nrrd) {
        if (nrrd->dims != dims) return Result<Volume>::failure("ITK and the NRRD header disagree on the dims", where);
        spacing = nrrd->geometry.spacingMm;
        origin = nrrd->geometry.originMm;
        direction = nrrd->geometry.direction;
    }
    for (int d = 0; d < 3; ++d) {
        if (dims[d] <= 0) return Result<Volume>::failure("dims must be positive", where);
        if (!std::isfinite(spacing[d]) || spacing[d] <= 0) {
            char buffer[128];
            std::snprintf(buffer, sizeof buffer, "spacing %g along axis %d is invalid (must be finite and positive)", spacing[d], d);
            return Result<Volume>::failure(buffer, where);
        }
        if (!std::isfinite(origin[d])) return Result<Volume>::failure("origin is not finite", where);
    }
    for (double v : direction.a)
        if (!std::isfinite(v)) return Result<Volume>::failure("direction matrix is not finite", where);
    if (std::abs(direction.determinant()) < 1e-6) return Result<Volume>::failure("direction matrix is singular", where);
    for (int c = 0; c < 3; ++c) direction.setColumn(c, geom::normalized(direction.column(c)));

    uint64_t count = 1;
    for (auto d : dims) {
        if (count > (uint64_t(1) << 62) / static_cast<uint64_t>(d))
            return Result<Volume>::failure("dims are too large to address", where);
        count *= static_cast<uint64_t>(d);
    }
    const uint64_t pixelBytes = count * bytesPerVoxel(*type) * static_cast<uint64_t>(volumes);
    if (auto ok = options.budget.check(count, bytesPerVoxel(*type), "dims " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                                                                         std::to_string(dims[2]) + " " + scalarTypeName(*type));
        !ok)
        return Result<Volume>::failure(ok.errorText(), where);
    // ITK reads a 4-D file whole; the other volumes are dropped after the read.
    if (volumes > 1)
        if (auto ok = options.budget.check(count * static_cast<uint64_t>(volumes + 1), bytesPerVoxel(*type),
                                           "reading volume " + std::to_string(volumeIndex) + " of " + std::to_string(volumes) + " (ITK reads all of them)");
            !ok)
            return Result<Volume>::failure(ok.errorText(), where);
    if (format == VolumeFormat::MetaImage)
        if (auto ok = checkMetaImageLocalData(path, pixelBytes); !ok) return Result<Volume>::failureFrom(ok);
    if (auto ok = checkDetachedData(path, io, pixelBytes); !ok) return Result<Volume>::failureFrom(ok);

    auto volume = Volume::allocate(dims, *type, options.budget);
    if (!volume) return Result<Volume>::failure(volume.errorText(), where);
    if (options.progress && !options.progress(0.1, "reading")) return Result<Volume>::failure("cancelled", where);
    try {
        itk::ImageIORegion region(nd);
        for (unsigned d = 0; d < nd; ++d) {
            region.SetIndex(d, 0);
            region.SetSize(d, io->GetDimensions(d));
        }
        io->SetIORegion(region);
        if (volumes == 1) {
            io->Read(volume->data());
        } else {
            const std::size_t bytes = bytesPerVoxel(*type);
            std::vector<std::byte> all(static_cast<std::size_t>(count * static_cast<uint64_t>(volumes)) * bytes);
            io->Read(all.data());
            auto* out = static_cast<std::byte*>(volume->data());
            if (componentVolumes) {  // voxel-interleaved: component t of voxel v at (v·volumes + t)
                for (uint64_t v = 0; v < count; ++v)
                    std::memcpy(out + v * bytes, all.data() + (v * static_cast<uint64_t>(volumes) + static_cast<uint64_t>(volumeIndex)) * bytes, bytes);
            } else {
                std::memcpy(out, all.data() + count * static_cast<uint64_t>(volumeIndex) * bytes, count * bytes);
            }
        }
    } catch (const itk::ExceptionObject& e) {
        return Result<Volume>::failure("could not read the voxels: " + describe(e), where);
    } catch (const std::exception& e) {
        return Result<Volume>::failure(std::string("could not read the voxels: ") + e.what(), where);
    }
    volume->geometry.spacingMm = spacing;
    volume->geometry.originMm = origin;
    volume->geometry.direction = direction;
    volume->report.volumeCount = volumes;
    volume->report.volumeIndex = volumeIndex;
    if (nrrd) {
        volume->report.orientationSource = nrrd->orientationSource;
        volume->report.warnings = nrrd->warnings;
    } else if (format == VolumeFormat::MetaImage) {
        volume->report.orientationSource = "TransformMatrix";
    }
    return volume;
}

Status writeItkImage(const Volume& volume, const fs::path& path, VolumeFormat format) {
    const std::string where = path.string();
    if (volume.empty()) return Status::failure("nothing to write (empty volume)", where);
    if (!volume.geometry.isAffine())
        return Status::failure("the volume has per-slice positions (missing slices or uneven spacing), which only a DICOM series can hold", where);
    const Mat3d& d = volume.geometry.direction;
    const bool orthonormal = std::abs(geom::dot(d.column(0), d.column(1))) < 1e-6 && std::abs(geom::dot(d.column(0), d.column(2))) < 1e-6 &&
                             std::abs(geom::dot(d.column(1), d.column(2))) < 1e-6;
    if (!orthonormal && format == VolumeFormat::Nifti)
        return Status::failure("NIfTI cannot hold a sheared (gantry-tilted) grid; write NRRD, MetaImage or a DICOM series", where);

    // Write under the final file names in a private folder beside the target, then rename each file
    // into place: detached headers (.mhd, .nhdr) name their data file, so the names must not change.
    std::error_code ec;
    const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(folder, ec)) return Status::failure("folder " + folder.string() + " does not exist", where);
    std::random_device rd;
    const fs::path temp = folder / (".isolab-write-" + std::to_string(rd()));
    if (!fs::create_directory(temp, ec)) return Status::failure("cannot create a temporary folder: " + ec.message(), where);
    struct Cleanup {
        fs::path p;
        ~Cleanup() { std::error_code e; fs::remove_all(p, e); }
    } cleanup{temp};

    const fs::path tempFile = temp / path.filename();
    itk::ImageIOBase::Pointer io = makeIo(format);
    try {
        io->SetNumberOfDimensions(3);
        for (unsigned a = 0; a < 3; ++a) {
            io->SetDimensions(a, static_cast<itk::SizeValueType>(volume.dims()[a]));
            io->SetSpacing(a, volume.geometry.spacingMm[a]);
            io->SetOrigin(a, volume.geometry.originMm[static_cast<int>(a)]);
            const Vec3d c = d.column(static_cast<int>(a));
            io->SetDirection(a, std::vector<double>{c.x, c.y, c.z});
        }
        io->SetNumberOfComponents(1);
        io->SetPixelType(itk::IOPixelEnum::SCALAR);
        io->SetComponentType(itkFromScalarType(volume.scalarType()));
        const std::string name = lowerName(path);
        io->SetUseCompression(endsWith(name, ".gz") || endsWith(name, ".nrrd") || endsWith(name, ".mha"));
        io->SetFileName(tempFile.c_str());
        itk::ImageIORegion region(3);
        for (unsigned a = 0; a < 3; ++a) {
            region.SetIndex(a, 0);
            region.SetSize(a, static_cast<itk::SizeValueType>(volume.dims()[a]));
        }
        io->SetIORegion(region);
        io->WriteImageInformation();
        io->Write(volume.data());
    } catch (const itk::ExceptionObject& e) {
        return Status::failure("could not write: " + describe(e), where);
    }
    // A detached header's data file (e.g. name.raw) must not overwrite another volume's data.
    const bool targetExisted = fs::exists(path, ec);
    for (const auto& entry : fs::directory_iterator(temp, ec)) {
        const fs::path destination = folder / entry.path().filename();
        if (entry.path().filename() != path.filename() && !targetExisted && fs::exists(destination, ec))
            return Status::failure("its data file " + destination.filename().string() + " already exists and belongs to another file; choose another name", where);
    }
    for (const auto& entry : fs::directory_iterator(temp, ec)) {
        fs::rename(entry.path(), folder / entry.path().filename(), ec);
        if (ec) return Status::failure("could not move the written file into place: " + ec.message(), where);
    }
    return Ok{};
}

}  // namespace isolab::volume::detail
