#include "io/NiftiFile.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

namespace isolab::volume::detail {
namespace fs = std::filesystem;

namespace {

// NIfTI-1 datatype codes.
constexpr int16_t kUInt8 = 2, kInt16 = 4, kInt32 = 8, kFloat32 = 16, kFloat64 = 64, kInt8 = 256, kUInt16 = 512, kUInt32 = 768;

int storedBytes(int16_t datatype) {
    switch (datatype) {
    case kUInt8: case kInt8: return 1;
    case kInt16: case kUInt16: return 2;
    case kInt32: case kUInt32: case kFloat32: return 4;
    case kFloat64: return 8;
    default: return 0;
    }
}

const char* datatypeName(int16_t datatype) {
    switch (datatype) {
    case 1: return "binary";
    case 32: return "complex64";
    case 128: return "RGB24";
    case 1024: return "int64";
    case 1280: return "uint64";
    case 1536: return "float128";
    case 1792: return "complex128";
    case 2048: return "complex256";
    case 2304: return "RGBA32";
    default: return nullptr;
    }
}

template <class T>
void swapBytes(T& v) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    std::reverse(b, b + sizeof v);
}

struct GzFile {
    gzFile f = nullptr;
    explicit GzFile(const fs::path& p) : f(gzopen(p.c_str(), "rb")) {
        if (f) gzbuffer(f, 1 << 17);
    }
    ~GzFile() {
        if (f) gzclose(f);
    }
    GzFile(const GzFile&) = delete;
    GzFile& operator=(const GzFile&) = delete;
    /// Reads up to n bytes; returns the count, -1 on a stream error (corrupt gzip).
    int64_t read(void* into, uint64_t n) {
        uint64_t done = 0;
        auto* p = static_cast<unsigned char*>(into);
        while (done < n) {
            const auto want = static_cast<unsigned>(std::min<uint64_t>(n - done, 1u << 30));
            const int got = gzread(f, p + done, want);
            if (got < 0) return -1;
            if (got == 0) break;
            done += static_cast<uint64_t>(got);
        }
        return static_cast<int64_t>(done);
    }
};

template <class From, class To>
void convert(const unsigned char* src, To* dst, std::size_t n, bool swapped, bool scaled, double slope, double inter) {
    for (std::size_t i = 0; i < n; ++i) {
        From v;
        std::memcpy(&v, src + i * sizeof(From), sizeof(From));
        if (swapped) swapBytes(v);
        if (scaled) dst[i] = static_cast<To>(static_cast<double>(v) * slope + inter);
        else dst[i] = static_cast<To>(v);
    }
}

}  // namespace

Dims NiftiHeader::dims3() const {
    Dims d{1, 1, 1};
    for (int a = 0; a < std::min<int>(dim[0], 3); ++a) d[static_cast<std::size_t>(a)] = dim[static_cast<std::size_t>(a) + 1];
    return d;
}

Result<NiftiHeader> readNiftiHeader(const fs::path& path) {
    using R = Result<NiftiHeader>;
    const std::string where = path.string();
    GzFile in(path);
    if (!in.f) return R::failure("cannot open", where);
    unsigned char h[348] = {};
    const int64_t got = in.read(h, sizeof h);
    if (got < 0) return R::failure("corrupt gzip stream", where);
    if (got < 348) return R::failure("truncated: shorter than a NIfTI-1 header (348 bytes)", where);
    NiftiHeader header;
    int32_t sizeofHdr = 0;
    std::memcpy(&sizeofHdr, h, 4);
    header.swapped = sizeofHdr != 348;
    auto read = [&](std::size_t offset, auto value) {
        std::memcpy(&value, h + offset, sizeof value);
        if (header.swapped) swapBytes(value);
        return value;
    };
    if (read(0, int32_t{}) != 348) {
        if (read(0, int32_t{}) == 540) return R::failure("NIfTI-2 files are not supported (convert to NIfTI-1)", where);
        return R::failure("not a NIfTI-1 file (sizeof_hdr is not 348)", where);
    }
    if (std::memcmp(h + 344, "n+1", 4) == 0) header.singleFile = true;
    else if (std::memcmp(h + 344, "ni1", 4) == 0) header.singleFile = false;
    else return R::failure("not a NIfTI-1 file (bad magic)", where);
    if (!header.singleFile) return R::failure("a .hdr/.img pair named .nii is not supported", where);
    for (std::size_t d = 0; d < 8; ++d) header.dim[d] = read(40 + 2 * d, int16_t{});
    header.datatype = read(70, int16_t{});
    header.bitpix = read(72, int16_t{});
    for (std::size_t d = 0; d < 8; ++d) header.pixdim[d] = read(76 + 4 * d, float{});
    header.voxOffset = read(108, float{});
    header.sclSlope = read(112, float{});
    header.sclInter = read(116, float{});
    header.qformCode = read(252, int16_t{});
    header.sformCode = read(254, int16_t{});

    const int16_t nd = header.dim[0];
    if (nd < 1 || nd > 7) return R::failure("invalid dim[0] = " + std::to_string(nd) + " in the NIfTI header", where);
    for (int d = 1; d <= nd; ++d)
        if (header.dim[static_cast<std::size_t>(d)] < 1)
            return R::failure("dims must be positive (dim[" + std::to_string(d) + "] = " + std::to_string(header.dim[static_cast<std::size_t>(d)]) + ")", where);
    for (int d = 1; d <= std::min<int>(nd, 3); ++d) {
        const float p = header.pixdim[static_cast<std::size_t>(d)];
        if (!std::isfinite(p) || p <= 0) {
            char buffer[160];
            std::snprintf(buffer, sizeof buffer, "spacing pixdim[%d] = %g is invalid (must be finite and positive)", d, double(p));
            return R::failure(buffer, where);
        }
    }
    if (header.qformCode > 0)
        for (std::size_t o = 256; o < 280; o += 4)
            if (!std::isfinite(read(o, float{}))) return R::failure("the qform (orientation) holds a non-finite number", where);
    if (header.sformCode > 0)
        for (std::size_t o = 280; o < 328; o += 4)
            if (!std::isfinite(read(o, float{}))) return R::failure("the sform (orientation) holds a non-finite number", where);
    if (!std::isfinite(header.voxOffset) || header.voxOffset < 348 || header.voxOffset > float(1 << 30))
        return R::failure("invalid vox_offset in the NIfTI header", where);
    if (!std::isfinite(header.sclSlope) || !std::isfinite(header.sclInter))
        return R::failure("scl_slope or scl_inter is not finite", where);
    if (storedBytes(header.datatype) == 0) {
        const char* name = datatypeName(header.datatype);
        return R::failure(std::string("voxel type ") + (name ? name : "code " + std::to_string(header.datatype)) +
                              " is not supported (uint8, int8, int16, uint16, int32, uint32, float32, float64 are)",
                          where);
    }
    if (header.bitpix != 8 * storedBytes(header.datatype))
        return R::failure("bitpix " + std::to_string(header.bitpix) + " does not match the datatype", where);
    for (int d = 4; d <= nd; ++d)
        if (header.dim[static_cast<std::size_t>(d)] > 1)
            return R::failure(std::to_string(nd) + "-D images (time series) are not supported; extract one 3-D volume first", where);
    return header;
}

Result<ScalarType> niftiVolumeType(const NiftiHeader& header) {
    const bool scaled = header.scaled();
    switch (header.datatype) {
    case kUInt8: return scaled ? ScalarType::Float32 : ScalarType::UInt8;
    case kInt8: return scaled ? ScalarType::Float32 : ScalarType::Int16;
    case kInt16: return scaled ? ScalarType::Float32 : ScalarType::Int16;
    case kUInt16: return scaled ? ScalarType::Float32 : ScalarType::UInt16;
    case kInt32: return scaled ? ScalarType::Float64 : ScalarType::Int32;
    case kUInt32: return ScalarType::Float64;
    case kFloat32: return ScalarType::Float32;
    case kFloat64: return ScalarType::Float64;
    default: break;
    }
    return Result<ScalarType>::failure("unsupported NIfTI datatype " + std::to_string(header.datatype));
}

Status readNiftiVoxels(const fs::path& path, const NiftiHeader& header, Volume& volume, const std::function<bool(double)>& progress) {
    const std::string where = path.string();
    GzFile in(path);
    if (!in.f) return Status::failure("cannot open", where);
    // Skip the header and extensions up to vox_offset.
    std::vector<unsigned char> skip(static_cast<std::size_t>(header.voxOffset));
    if (in.read(skip.data(), skip.size()) != static_cast<int64_t>(skip.size()))
        return Status::failure("truncated: the file ends before the voxel data (vox_offset)", where);
    const auto count = static_cast<uint64_t>(volume.voxelCount());
    const int stored = storedBytes(header.datatype);
    const uint64_t total = count * static_cast<uint64_t>(stored);
    const bool scaled = header.scaled();
    const double slope = header.sclSlope, inter = header.sclInter;
    // Read in slabs of about 64 MiB, converting as we go.
    const uint64_t chunkVoxels = std::max<uint64_t>(1, (64ull << 20) / static_cast<uint64_t>(stored));
    std::vector<unsigned char> buffer(static_cast<std::size_t>(std::min(total, chunkVoxels * static_cast<uint64_t>(stored))));
    for (uint64_t first = 0; first < count; first += chunkVoxels) {
        const uint64_t n = std::min(chunkVoxels, count - first);
        const int64_t got = in.read(buffer.data(), n * static_cast<uint64_t>(stored));
        if (got < 0) return Status::failure("corrupt gzip stream in the voxel data", where);
        if (static_cast<uint64_t>(got) != n * static_cast<uint64_t>(stored)) {
            const uint64_t have = first * static_cast<uint64_t>(stored) + static_cast<uint64_t>(got);
            return Status::failure("truncated: the header promises " + formatBytes(total) + " of voxels but the file holds " + formatBytes(have), where);
        }
        volume.visitMutable([&](auto* out) {
            using To = std::remove_pointer_t<decltype(out)>;
            To* dst = out + first;
            const unsigned char* src = buffer.data();
            switch (header.datatype) {
            case kUInt8: convert<uint8_t>(src, dst, n, false, scaled, slope, inter); break;
            case kInt8: convert<int8_t>(src, dst, n, false, scaled, slope, inter); break;
            case kInt16: convert<int16_t>(src, dst, n, header.swapped, scaled, slope, inter); break;
            case kUInt16: convert<uint16_t>(src, dst, n, header.swapped, scaled, slope, inter); break;
            case kInt32: convert<int32_t>(src, dst, n, header.swapped, scaled, slope, inter); break;
            case kUInt32: convert<uint32_t>(src, dst, n, header.swapped, scaled, slope, inter); break;
            case kFloat32: convert<float>(src, dst, n, header.swapped, scaled, slope, inter); break;
            case kFloat64: convert<double>(src, dst, n, header.swapped, scaled, slope, inter); break;
            default: break;
            }
        });
        if (progress && !progress(double(first + n) / double(count))) return Status::failure("cancelled", where);
    }
    return Ok{};
}

}  // namespace isolab::volume::detail
