// NIfTI, NRRD and MetaImage through ITK's ImageIO objects. The header is read first and checked
// (dims, spacing, size against the memory budget, size against the file) before anything is
// allocated; the pixels are then read straight into the Volume's buffer.
#include "io/ItkImageIO.h"

#include <itkImageIOBase.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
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

std::string lowerName(const fs::path& p) {
    std::string s = p.filename().string();
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}
bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// ITK's messages carry file and line of ITK's source; keep only the description.
std::string describe(const itk::ExceptionObject& e) {
    std::string d = e.GetDescription();
    while (!d.empty() && (d.back() == '\n' || d.back() == ' ')) d.pop_back();
    return d.empty() ? std::string("ITK could not read it") : d;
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

/// For uncompressed single-file formats the pixels sit at the end of the file: a file shorter
/// than the header promises is truncated. ITK would otherwise read garbage or zero-fill.
Status checkUncompressedSize(const fs::path& path, VolumeFormat format, uint64_t pixelBytes) {
    const std::string name = lowerName(path);
    std::error_code ec;
    if (format == VolumeFormat::Nifti && endsWith(name, ".nii")) {
        std::ifstream in(path, std::ios::binary);
        char header[348] = {};
        in.read(header, sizeof header);
        if (in.gcount() < 348) return Status::failure("truncated: shorter than a NIfTI header", path.string());
        int32_t sizeofHdr = 0;
        float voxOffset = 0;
        std::memcpy(&sizeofHdr, header, 4);
        std::memcpy(&voxOffset, header + 108, 4);
        if (sizeofHdr != 348) {  // other byte order
            auto swap = [](auto& v) {
                auto* b = reinterpret_cast<unsigned char*>(&v);
                std::reverse(b, b + sizeof v);
            };
            swap(voxOffset);
        }
        const auto fileSize = fs::file_size(path, ec);
        if (ec) return Status::failure(ec.message(), path.string());
        if (!std::isfinite(voxOffset) || voxOffset < 0) return Status::failure("invalid vox_offset in the NIfTI header", path.string());
        const auto need = static_cast<uint64_t>(voxOffset) + pixelBytes;
        if (fileSize < need)
            return Status::failure("truncated: the header promises " + formatBytes(need) + " but the file has " + formatBytes(fileSize), path.string());
    }
    return Ok{};
}

/// ITK quietly replaces invalid NIfTI spacings (NaN, 0) by 1 mm, which would falsify the geometry,
/// so the header fields that define it are checked here first. gzread reads plain files too.
Status validateNiftiHeader(const fs::path& path) {
    const std::string where = path.string();
    gzFile in = gzopen(path.c_str(), "rb");
    if (!in) return Status::failure("cannot open", where);
    unsigned char h[348] = {};
    const int got = gzread(in, h, sizeof h);
    gzclose(in);
    if (got < 348) return Status::failure("truncated: shorter than a NIfTI-1 header (348 bytes)", where);
    int32_t sizeofHdr = 0;
    std::memcpy(&sizeofHdr, h, 4);
    const bool swapped = sizeofHdr != 348;
    auto read = [&](std::size_t offset, auto value) {
        std::memcpy(&value, h + offset, sizeof value);
        if (swapped) {
            auto* b = reinterpret_cast<unsigned char*>(&value);
            std::reverse(b, b + sizeof value);
        }
        return value;
    };
    if (read(0, int32_t{}) != 348) return Status::failure("not a NIfTI-1 file (sizeof_hdr is not 348)", where);
    if (std::memcmp(h + 344, "n+1", 4) != 0 && std::memcmp(h + 344, "ni1", 4) != 0)
        return Status::failure("not a NIfTI-1 file (bad magic)", where);
    const int16_t nd = read(40, int16_t{});
    if (nd < 1 || nd > 7) return Status::failure("invalid dim[0] = " + std::to_string(nd) + " in the NIfTI header", where);
    for (int d = 1; d <= nd; ++d) {
        const int16_t n = read(40 + 2 * static_cast<std::size_t>(d), int16_t{});
        if (n < 1) return Status::failure("dims must be positive (dim[" + std::to_string(d) + "] = " + std::to_string(n) + ")", where);
    }
    for (int d = 1; d <= std::min<int>(nd, 3); ++d) {
        const float p = read(76 + 4 * static_cast<std::size_t>(d), float{});
        if (!std::isfinite(p) || p <= 0) {
            char buffer[160];
            std::snprintf(buffer, sizeof buffer, "spacing pixdim[%d] = %g is invalid (must be finite and positive)", d, double(p));
            return Status::failure(buffer, where);
        }
    }
    const int16_t qform = read(252, int16_t{}), sform = read(254, int16_t{});
    if (qform > 0)
        for (std::size_t o = 256; o < 280; o += 4)
            if (!std::isfinite(read(o, float{}))) return Status::failure("the qform (orientation) holds a non-finite number", where);
    if (sform > 0)
        for (std::size_t o = 280; o < 328; o += 4)
            if (!std::isfinite(read(o, float{}))) return Status::failure("the sform (orientation) holds a non-finite number", where);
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
        auto trim = [](std::string& s) {
            while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
            while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.erase(0, 1);
        };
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

Result<Volume> readItkImage(const fs::path& path, VolumeFormat format, const ReadOptions& options) {
    const std::string where = path.string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return Result<Volume>::failure(fs::exists(path, ec) ? "not a regular file" : "no such file", where);
    if (fs::file_size(path, ec) == 0) return Result<Volume>::failure("empty file", where);

    if (format == VolumeFormat::Nifti)
        if (auto ok = validateNiftiHeader(path); !ok) return Result<Volume>::failureFrom(ok);
    itk::ImageIOBase::Pointer io = makeIo(format);
    const char* formatName = volumeFormatName(format);
    try {
        if (!io->CanReadFile(path.c_str()))
            return Result<Volume>::failure(std::string("not a readable ") + formatName + " file (bad or unsupported header)", where);
        io->SetFileName(path.c_str());
        io->ReadImageInformation();
    } catch (const itk::ExceptionObject& e) {
        return Result<Volume>::failure(std::string("invalid ") + formatName + " header: " + describe(e), where);
    } catch (const std::exception& e) {
        return Result<Volume>::failure(std::string("invalid ") + formatName + " header: " + e.what(), where);
    }

    const unsigned nd = io->GetNumberOfDimensions();
    if (nd < 2) return Result<Volume>::failure("has " + std::to_string(nd) + " dimension(s); a volume needs 2 or 3", where);
    for (unsigned d = 3; d < nd; ++d)
        if (io->GetDimensions(d) > 1) return Result<Volume>::failure(std::to_string(nd) + "-D images (time series) are not supported; extract one 3-D volume first", where);
    if (io->GetNumberOfComponents() != 1)
        return Result<Volume>::failure("has " + std::to_string(io->GetNumberOfComponents()) + " components per voxel; only scalar volumes are supported", where);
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
    const uint64_t pixelBytes = count * bytesPerVoxel(*type);
    if (auto ok = options.budget.check(count, bytesPerVoxel(*type), "dims " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                                                                         std::to_string(dims[2]) + " " + scalarTypeName(*type));
        !ok)
        return Result<Volume>::failure(ok.errorText(), where);
    if (auto ok = checkUncompressedSize(path, format, pixelBytes); !ok) return Result<Volume>::failureFrom(ok);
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
        io->Read(volume->data());
    } catch (const itk::ExceptionObject& e) {
        return Result<Volume>::failure("could not read the voxels: " + describe(e), where);
    } catch (const std::exception& e) {
        return Result<Volume>::failure(std::string("could not read the voxels: ") + e.what(), where);
    }
    volume->geometry.spacingMm = spacing;
    volume->geometry.originMm = origin;
    volume->geometry.direction = direction;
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
    for (const auto& entry : fs::directory_iterator(temp, ec)) {
        fs::rename(entry.path(), folder / entry.path().filename(), ec);
        if (ec) return Status::failure("could not move the written file into place: " + ec.message(), where);
    }
    return Ok{};
}

}  // namespace isolab::volume::detail
