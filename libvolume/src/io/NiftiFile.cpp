#include "io/NiftiFile.h"
#include "io/FileNames.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <system_error>
#include <vector>

namespace isolab::volume::detail {
namespace fs = std::filesystem;

namespace {

// NIfTI datatype codes (the same in NIfTI-1, NIfTI-2 and, for the first five, Analyze 7.5).
constexpr int16_t kUInt8 = 2, kInt16 = 4, kInt32 = 8, kFloat32 = 16, kFloat64 = 64, kInt8 = 256, kUInt16 = 512, kUInt32 = 768;

/// Largest axis we accept (the streamed reader and Volume index with int64; this keeps products sane).
constexpr int64_t kMaxAxis = (int64_t(1) << 31) - 1;

int bytesOfType(int16_t datatype) {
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
    /// Skips n bytes; returns the count skipped (less at the end), -1 on a stream error.
    int64_t skip(uint64_t n) {
        std::vector<unsigned char> scratch(static_cast<std::size_t>(std::min<uint64_t>(n, 1u << 20)));
        uint64_t done = 0;
        while (done < n) {
            const int64_t got = read(scratch.data(), std::min<uint64_t>(n - done, scratch.size()));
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


/// The header and data files of a path: x.nii → (x.nii, x.nii); x.hdr or x.img → (x.hdr, x.img),
/// each possibly with .gz. The data file of a pair is the first that exists; empty when none does.
struct PairFiles {
    fs::path header, data;
    bool pair = false;
};
PairFiles pairFiles(const fs::path& path) {
    const std::string name = lowerName(path);
    const bool gz = endsWith(name, ".gz");
    const std::string core = gz ? name.substr(0, name.size() - 3) : name;
    PairFiles files{path, path, false};
    if (!endsWith(core, ".hdr") && !endsWith(core, ".img")) return files;
    files.pair = true;
    const std::string original = path.filename().string();
    const std::string stem = original.substr(0, core.size() - 4);
    const std::string ext = original.substr(core.size() - 4, 4);  // keeps the case: .hdr, .HDR
    const bool upper = std::isupper(static_cast<unsigned char>(ext[1])) != 0;
    const std::string hdr = upper ? ".HDR" : ".hdr", img = upper ? ".IMG" : ".img";
    auto firstExisting = [&](const std::string& e) {
        std::error_code ec;
        for (const std::string& candidate : {stem + e + (gz ? ".gz" : ""), stem + e, stem + e + ".gz"})
            if (fs::is_regular_file(path.parent_path() / candidate, ec)) return path.parent_path() / candidate;
        return fs::path{};
    };
    files.header = endsWith(core, ".hdr") ? path : firstExisting(hdr);
    files.data = endsWith(core, ".img") ? path : firstExisting(img);
    return files;
}

/// Voxel centre positions of the 8 corners of the volume under an affine map (columns, offset).
std::array<Vec3d, 8> corners(const Mat3d& m, const Vec3d& offset, const Dims& dims) {
    std::array<Vec3d, 8> c;
    for (int n = 0; n < 8; ++n) {
        const Vec3d ijk{(n & 1) ? double(dims[0] - 1) : 0.0, (n & 2) ? double(dims[1] - 1) : 0.0, (n & 4) ? double(dims[2] - 1) : 0.0};
        c[static_cast<std::size_t>(n)] = m * ijk + offset;
    }
    return c;
}

double angleDegrees(const Vec3d& a, const Vec3d& b) {
    const double c = std::clamp(geom::dot(geom::normalized(a), geom::normalized(b)), -1.0, 1.0);
    return geom::degreesFromRadians(std::acos(c));
}

/// RAS mm (NIfTI's world) → LPS mm (Isolab's, DICOM's, ITK's): x and y change sign.
Vec3d lpsFromRas(const Vec3d& v) { return {-v.x, -v.y, v.z}; }

struct Affine {
    Mat3d m;  ///< columns: RAS mm per voxel step along i, j, k
    Vec3d offset;
};

Affine qformAffine(const NiftiHeader& h) {
    // nifti1.h, method 2: R from the unit quaternion (a, b, c, d), a = sqrt(1 - b² - c² - d²);
    // [x y z] = R [pixdim1·i, pixdim2·j, qfac·pixdim3·k] + qoffset, qfac = pixdim[0] (±1, 0 → 1).
    double b = h.quatern[0], c = h.quatern[1], d = h.quatern[2];
    double a2 = 1.0 - (b * b + c * c + d * d);
    double a = 0;
    if (a2 < 1e-7) {  // nifti1_io: a is 0 and (b, c, d) is normalised (a 180° rotation)
        const double s = 1.0 / std::sqrt(b * b + c * c + d * d);
        b *= s, c *= s, d *= s;
    } else {
        a = std::sqrt(a2);
    }
    Mat3d r;
    r(0, 0) = a * a + b * b - c * c - d * d, r(0, 1) = 2 * (b * c - a * d), r(0, 2) = 2 * (b * d + a * c);
    r(1, 0) = 2 * (b * c + a * d), r(1, 1) = a * a + c * c - b * b - d * d, r(1, 2) = 2 * (c * d - a * b);
    r(2, 0) = 2 * (b * d - a * c), r(2, 1) = 2 * (c * d + a * b), r(2, 2) = a * a + d * d - c * c - b * b;
    const double qfac = h.pixdim[0] < 0 ? -1.0 : 1.0;
    Affine q;
    q.m = Mat3d::fromColumns(r.column(0) * h.pixdim[1], r.column(1) * h.pixdim[2], r.column(2) * (qfac * h.pixdim[3]));
    q.offset = Vec3d{h.qoffset[0], h.qoffset[1], h.qoffset[2]};
    return q;
}

Affine sformAffine(const NiftiHeader& h) {
    // nifti1.h, method 3: x = srow_x · (i, j, k, 1), and so on for y, z.
    Affine s;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) s.m(r, c) = h.srow[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        s.offset[r] = h.srow[static_cast<std::size_t>(r)][3];
    }
    return s;
}

std::string fixed(double v, int digits) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
    return buffer;
}

}  // namespace

Dims NiftiHeader::dims3() const {
    Dims d{1, 1, 1};
    for (int a = 0; a < std::min<int64_t>(dim[0], 3); ++a) d[static_cast<std::size_t>(a)] = dim[static_cast<std::size_t>(a) + 1];
    return d;
}

int64_t NiftiHeader::volumeCount() const {
    int64_t n = 1;
    for (int64_t a = 4; a <= dim[0]; ++a) n *= dim[static_cast<std::size_t>(a)];
    return n;
}

int NiftiHeader::storedBytes() const { return bytesOfType(datatype); }

Result<NiftiHeader> readNiftiHeader(const fs::path& path) {
    using R = Result<NiftiHeader>;
    const PairFiles files = pairFiles(path);
    if (files.header.empty()) return R::failure("the header (.hdr) of this .img is missing", path.string());
    const std::string where = files.header.string();
    GzFile in(files.header);
    if (!in.f) return R::failure("cannot open", where);
    unsigned char h[540] = {};
    const int64_t got = in.read(h, sizeof h);
    if (got < 0) return R::failure("corrupt gzip stream", where);
    if (got < 348) return R::failure("truncated: shorter than a NIfTI-1 header (348 bytes)", where);
    NiftiHeader header;
    header.headerFile = files.header;
    int32_t sizeofHdr = 0;
    std::memcpy(&sizeofHdr, h, 4);
    int32_t swappedSize = sizeofHdr;
    swapBytes(swappedSize);
    if (sizeofHdr == 348 || sizeofHdr == 540) header.swapped = false;
    else if (swappedSize == 348 || swappedSize == 540) header.swapped = true;
    else return R::failure("not a NIfTI or Analyze file (sizeof_hdr is neither 348 nor 540)", where);
    auto read = [&](std::size_t offset, auto value) {
        std::memcpy(&value, h + offset, sizeof value);
        if (header.swapped) swapBytes(value);
        return value;
    };
    const int32_t size = read(0, int32_t{});
    bool pairMagic = false;
    if (size == 540) {
        if (got < 540) return R::failure("truncated: shorter than a NIfTI-2 header (540 bytes)", where);
        // nifti2.h: magic "n+2\0\r\n\032\n" (one file) or "ni2\0\r\n\032\n" (pair); the last 4 bytes catch
        // files mangled by text-mode transfers.
        static const unsigned char tail[4] = {'\r', '\n', 0x1a, '\n'};
        if (std::memcmp(h + 4, "n+2", 4) == 0) pairMagic = false;
        else if (std::memcmp(h + 4, "ni2", 4) == 0) pairMagic = true;
        else return R::failure("not a NIfTI-2 file (bad magic)", where);
        if (std::memcmp(h + 8, tail, 4) != 0) return R::failure("corrupt NIfTI-2 magic (the file went through a text-mode transfer?)", where);
        header.kind = NiftiKind::Nifti2;
        header.datatype = read(12, int16_t{});
        header.bitpix = read(14, int16_t{});
        for (std::size_t d = 0; d < 8; ++d) header.dim[d] = read(16 + 8 * d, int64_t{});
        for (std::size_t d = 0; d < 8; ++d) header.pixdim[d] = read(104 + 8 * d, double{});
        header.voxOffset = read(168, int64_t{});
        header.sclSlope = read(176, double{});
        header.sclInter = read(184, double{});
        header.qformCode = read(344, int32_t{});
        header.sformCode = read(348, int32_t{});
        for (std::size_t q = 0; q < 3; ++q) header.quatern[q] = read(352 + 8 * q, double{});
        for (std::size_t q = 0; q < 3; ++q) header.qoffset[q] = read(376 + 8 * q, double{});
        for (std::size_t r = 0; r < 3; ++r)
            for (std::size_t c = 0; c < 4; ++c) header.srow[r][c] = read(400 + 32 * r + 8 * c, double{});
    } else {
        if (std::memcmp(h + 344, "n+1", 4) == 0) header.kind = NiftiKind::Nifti1;
        else if (std::memcmp(h + 344, "ni1", 4) == 0) header.kind = NiftiKind::Nifti1, pairMagic = true;
        else if (files.pair) header.kind = NiftiKind::Analyze75;  // Analyze 7.5 has no magic
        else return R::failure("not a NIfTI-1 file (bad magic)", where);
        for (std::size_t d = 0; d < 8; ++d) header.dim[d] = read(40 + 2 * d, int16_t{});
        header.datatype = read(70, int16_t{});
        header.bitpix = read(72, int16_t{});
        for (std::size_t d = 0; d < 8; ++d) header.pixdim[d] = read(76 + 4 * d, float{});
        const float voxOffset = read(108, float{});
        if (!std::isfinite(voxOffset) || voxOffset < 0 || voxOffset > float(int64_t(1) << 40) || voxOffset != std::floor(voxOffset))
            return R::failure("invalid vox_offset in the NIfTI header", where);
        header.voxOffset = static_cast<int64_t>(voxOffset);
        if (header.kind != NiftiKind::Analyze75) {
            header.sclSlope = read(112, float{});
            header.sclInter = read(116, float{});
            header.qformCode = read(252, int16_t{});
            header.sformCode = read(254, int16_t{});
            for (std::size_t q = 0; q < 3; ++q) header.quatern[q] = read(256 + 4 * q, float{});
            for (std::size_t q = 0; q < 3; ++q) header.qoffset[q] = read(268 + 4 * q, float{});
            for (std::size_t r = 0; r < 3; ++r)
                for (std::size_t c = 0; c < 4; ++c) header.srow[r][c] = read(280 + 16 * r + 4 * c, float{});
        }
    }
    const bool isPair = pairMagic || header.kind == NiftiKind::Analyze75;
    if (isPair && !files.pair) return R::failure("a .hdr/.img pair named .nii is not supported (rename it .hdr)", where);
    if (isPair) {
        if (files.data.empty()) return R::failure("the data file (.img) of this header is missing", where);
        header.dataFile = files.data;
    } else {
        header.dataFile = files.header;  // "n+1"/"n+2" in a .hdr: the voxels follow the header
    }

    const int64_t nd = header.dim[0];
    if (nd < 1 || nd > 7) return R::failure("invalid dim[0] = " + std::to_string(nd) + " in the NIfTI header", where);
    for (int64_t d = 1; d <= nd; ++d) {
        const int64_t n = header.dim[static_cast<std::size_t>(d)];
        if (n < 1) return R::failure("dims must be positive (dim[" + std::to_string(d) + "] = " + std::to_string(n) + ")", where);
        if (n > kMaxAxis) return R::failure("dims are too large (dim[" + std::to_string(d) + "] = " + std::to_string(n) + ")", where);
    }
    {
        uint64_t count = 1;
        for (int64_t d = 1; d <= nd; ++d) {
            const auto n = static_cast<uint64_t>(header.dim[static_cast<std::size_t>(d)]);
            if (count > (uint64_t(1) << 59) / n) return R::failure("dims are too large to address", where);
            count *= n;
        }
    }
    for (int d = 1; d <= std::min<int>(static_cast<int>(nd), 3); ++d) {
        const double p = header.pixdim[static_cast<std::size_t>(d)];
        if (!std::isfinite(p) || p <= 0) {
            char buffer[160];
            std::snprintf(buffer, sizeof buffer, "spacing pixdim[%d] = %g is invalid (must be finite and positive)", d, p);
            return R::failure(buffer, where);
        }
    }
    if (header.qformCode > 0) {
        for (double v : header.quatern)
            if (!std::isfinite(v)) return R::failure("the qform (orientation) holds a non-finite number", where);
        for (double v : header.qoffset)
            if (!std::isfinite(v)) return R::failure("the qform (orientation) holds a non-finite number", where);
        if (!std::isfinite(header.pixdim[0])) return R::failure("the qform (orientation) holds a non-finite number", where);
    }
    if (header.sformCode > 0)
        for (const auto& row : header.srow)
            for (double v : row)
                if (!std::isfinite(v)) return R::failure("the sform (orientation) holds a non-finite number", where);
    const int64_t minOffset = isPair ? 0 : (header.kind == NiftiKind::Nifti2 ? 540 : 348);
    if (header.voxOffset < minOffset || header.voxOffset > (int64_t(1) << 40))
        return R::failure("invalid vox_offset " + std::to_string(header.voxOffset) + " in the NIfTI header", where);
    if (!std::isfinite(header.sclSlope) || !std::isfinite(header.sclInter))
        return R::failure("scl_slope or scl_inter is not finite", where);
    if (header.storedBytes() == 0) {
        const char* name = datatypeName(header.datatype);
        return R::failure(std::string("voxel type ") + (name ? name : "code " + std::to_string(header.datatype)) +
                              " is not supported (uint8, int8, int16, uint16, int32, uint32, float32, float64 are)",
                          where);
    }
    if (header.bitpix != 8 * header.storedBytes())
        return R::failure("bitpix " + std::to_string(header.bitpix) + " does not match the datatype", where);
    return header;
}

Result<NiftiOrientation> niftiOrientation(const NiftiHeader& h) {
    NiftiOrientation o;
    const Dims dims = h.dims3();
    Affine affine;
    if (h.kind == NiftiKind::Analyze75 || (h.qformCode <= 0 && h.sformCode <= 0)) {
        // Method 1 (nifti1.h, "for ANALYZE 7.5 compatibility"): x = pixdim1·i, y = pixdim2·j,
        // z = pixdim3·k in RAS, no rotation, voxel 0 at the world origin. In LPS: i → right (-x),
        // j → anterior (-y), k → superior (+z).
        affine.m = Mat3d::fromColumns({h.pixdim[1], 0, 0}, {0, h.pixdim[2], 0}, {0, 0, h.pixdim[3]});
        if (h.kind == NiftiKind::Analyze75) {
            o.source = "none (Analyze 7.5)";
            o.warnings.push_back("Analyze 7.5 header (no NIfTI magic): the orientation is unknown; read with NIfTI method 1 "
                                 "(i to the patient's right, j anterior, k superior, origin at voxel 0), so left and right may be swapped");
        } else {
            o.source = "none (NIfTI method 1)";
            o.warnings.push_back("qform_code and sform_code are 0: the orientation is unknown; read with NIfTI method 1 "
                                 "(i to the patient's right, j anterior, k superior, origin at voxel 0), so left and right may be swapped");
        }
    } else if (h.sformCode > 0) {
        affine = sformAffine(h);
        o.source = "sform";
        if (std::abs(affine.m.determinant()) < 1e-12) return Result<NiftiOrientation>::failure("the sform is singular", h.headerFile.string());
        if (h.qformCode > 0) {
            const Affine q = qformAffine(h);
            const auto cs = corners(affine.m, affine.offset, dims), cq = corners(q.m, q.offset, dims);
            double distance = 0, angle = 0;
            for (std::size_t n = 0; n < 8; ++n) distance = std::max(distance, geom::norm(cs[n] - cq[n]));
            for (int c = 0; c < 3; ++c) angle = std::max(angle, angleDegrees(affine.m.column(c), q.m.column(c)));
            if (distance > 0.1 || angle > 0.1)
                o.warnings.push_back("the qform and the sform disagree (up to " + fixed(distance, 2) + " mm at the corners of the volume, " +
                                     fixed(angle, 2) + " degrees between axes); the sform is used, as FSL, SPM and nibabel do");
        }
        // Shear: the sform's columns need not be orthogonal; the affine is kept as it is.
        double shear = 0;
        for (int a = 0; a < 3; ++a)
            for (int b = a + 1; b < 3; ++b) shear = std::max(shear, std::abs(90.0 - angleDegrees(affine.m.column(a), affine.m.column(b))));
        if (shear > 0.001)
            o.warnings.push_back("the sform has shear (its axes are up to " + fixed(shear, 3) +
                                 " degrees from orthogonal): kept exactly, not orthogonalised (NIfTI writers that need a qform cannot store it)");
    } else {
        affine = qformAffine(h);
        o.source = "qform";
    }
    // LPS: negate the x and y rows of the RAS affine.
    Mat3d lps;
    for (int c = 0; c < 3; ++c) lps.setColumn(c, lpsFromRas(affine.m.column(c)));
    for (int c = 0; c < 3; ++c) {
        const double s = geom::norm(lps.column(c));
        if (!std::isfinite(s) || s <= 0) return Result<NiftiOrientation>::failure("the orientation gives a zero spacing", h.headerFile.string());
        o.geometry.spacingMm[static_cast<std::size_t>(c)] = s;
        o.geometry.direction.setColumn(c, lps.column(c) / s);
    }
    o.geometry.originMm = lpsFromRas(affine.offset);
    return o;
}

Result<int64_t> niftiVolumeIndex(const NiftiHeader& header, int volumeIndex) {
    const int64_t count = header.volumeCount();
    const std::string where = header.headerFile.string();
    if (volumeIndex < 0) {
        if (count == 1) return int64_t{0};
        return Result<int64_t>::failure(std::to_string(header.dim[0]) + "-D image with " + std::to_string(count) +
                                            " volumes (only 3-D volumes are read): choose one (isolab-cli --volume N, N from 0 to " + std::to_string(count - 1) + ")",
                                        where);
    }
    if (volumeIndex >= count)
        return Result<int64_t>::failure("volume " + std::to_string(volumeIndex) + " does not exist: the file has " + std::to_string(count) +
                                            (count == 1 ? " volume (index 0)" : " volumes (0 to " + std::to_string(count - 1) + ")"),
                                        where);
    return int64_t{volumeIndex};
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

uint64_t niftiVolumeOffset(const NiftiHeader& header, int64_t index) {
    const Dims d = header.dims3();
    const uint64_t volumeBytes = static_cast<uint64_t>(d[0] * d[1] * d[2]) * static_cast<uint64_t>(header.storedBytes());
    return static_cast<uint64_t>(header.voxOffset) + volumeBytes * static_cast<uint64_t>(index);
}

Status readNiftiVoxels(const NiftiHeader& header, int64_t index, Volume& volume, const std::function<bool(double)>& progress) {
    const std::string where = header.dataFile.string();
    GzFile in(header.dataFile);
    if (!in.f) return Status::failure("cannot open", where);
    // Skip the header, extensions and earlier volumes.
    const uint64_t offset = niftiVolumeOffset(header, index);
    const int64_t skipped = in.skip(offset);
    if (skipped < 0) return Status::failure("corrupt gzip stream", where);
    if (static_cast<uint64_t>(skipped) != offset)
        return Status::failure(index == 0 ? std::string("truncated: the file ends before the voxel data (vox_offset)")
                                          : "truncated: the file ends before volume " + std::to_string(index),
                               where);
    const auto count = static_cast<uint64_t>(volume.voxelCount());
    const int stored = header.storedBytes();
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
            return Status::failure("truncated: the header promises " + formatBytes(total) + " of voxels" +
                                       (header.volumeCount() > 1 ? " in volume " + std::to_string(index) : std::string()) +
                                       " but the file holds " + formatBytes(have),
                                   where);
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

Result<Volume> readNiftiVolume(const fs::path& path, const ReadOptions& options) {
    using R = Result<Volume>;
    const std::string where = path.string();
    auto header = readNiftiHeader(path);
    if (!header) return R::failureFrom(header);
    auto index = niftiVolumeIndex(*header, options.volumeIndex);
    if (!index) return R::failureFrom(index);
    auto type = niftiVolumeType(*header);
    if (!type) return R::failure(type.errorText(), where);
    auto orientation = niftiOrientation(*header);
    if (!orientation) return R::failureFrom(orientation);
    const Dims dims = header->dims3();
    const auto count = static_cast<uint64_t>(dims[0] * dims[1] * dims[2]);
    if (auto ok = options.budget.check(count, bytesPerVoxel(*type), "dims " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                                                                         std::to_string(dims[2]) + " " + scalarTypeName(*type));
        !ok)
        return R::failure(ok.errorText(), where);
    // An uncompressed data file must hold the voxels (a gzip one is checked while reading).
    {
        std::error_code ec;
        const std::string dataName = lowerName(header->dataFile);
        const uint64_t need = niftiVolumeOffset(*header, *index + 1);
        const auto size = fs::file_size(header->dataFile, ec);
        if (!endsWith(dataName, ".gz") && !ec && size < need) {
            const uint64_t start = niftiVolumeOffset(*header, *index);
            return R::failure("truncated: the header promises " + formatBytes(need - start) + " of voxels" +
                                  (header->volumeCount() > 1 ? " in volume " + std::to_string(*index) : std::string()) + " but the file holds " +
                                  formatBytes(size > start ? size - start : 0),
                              header->dataFile.string());
        }
    }
    auto volume = Volume::allocate(dims, *type, options.budget);
    if (!volume) return R::failure(volume.errorText(), where);
    if (options.progress && !options.progress(0.1, "reading")) return R::failure("cancelled", where);
    std::function<bool(double)> progress;
    if (options.progress) progress = [&](double f) { return options.progress(0.1 + 0.9 * f, "reading"); };
    if (auto ok = readNiftiVoxels(*header, *index, *volume, progress); !ok) return R::failureFrom(ok);
    volume->geometry = orientation->geometry;
    volume->report.warnings = orientation->warnings;
    volume->report.orientationSource = orientation->source;
    volume->report.volumeCount = header->volumeCount();
    volume->report.volumeIndex = *index;
    return volume;
}

}  // namespace isolab::volume::detail
