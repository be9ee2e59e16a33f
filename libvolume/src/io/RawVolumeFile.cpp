// Uncompressed volume files, read a run of slices at a time: the layout readers' shared helpers, the
// dispatch by format and the raw slice reading. The headers are parsed one format a file: NRRD
// (RawVolumeNrrd.cpp), MetaImage (RawVolumeMetaImage.cpp), NIfTI-1/-2 and Analyze (RawVolumeNifti.cpp).
// Slices are read with pread (no shared file position, no mapping of the whole file).
#include "isolab/volume/RawVolumeFile.h"
#include "io/FileNames.h"
#include "io/RawVolumeHeaders.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

namespace isolab::volume {
namespace fs = std::filesystem;

std::size_t bytesPerSample(RawSampleType type) {
    switch (type) {
    case RawSampleType::UInt8: case RawSampleType::Int8: return 1;
    case RawSampleType::Int16: case RawSampleType::UInt16: return 2;
    case RawSampleType::Int32: case RawSampleType::UInt32: case RawSampleType::Float32: return 4;
    case RawSampleType::Float64: return 8;
    }
    return 1;
}

bool RawVolumeLayout::needsConversion() const {
    constexpr bool hostBigEndian = std::endian::native == std::endian::big;
    if (scaled) return true;
    if (bytesPerSample(sampleType) > 1 && bigEndian != hostBigEndian) return true;
    return sampleType == RawSampleType::Int8 || sampleType == RawSampleType::UInt32;
}

namespace detail {

/// Picks volume `volumeIndex` of a 4-D layout (-1: the file must hold one volume).
Status chooseVolume(RawVolumeLayout& layout, int64_t volumeIndex) {
    if (volumeIndex < 0 && layout.volumeCount > 1)
        return Status::failure("4-D image with " + std::to_string(layout.volumeCount) +
                               " volumes (only 3-D volumes are read): choose one (isolab-cli --volume N, N from 0 to " +
                               std::to_string(layout.volumeCount - 1) + ")");
    if (volumeIndex >= layout.volumeCount)
        return Status::failure("volume " + std::to_string(volumeIndex) + " does not exist: the file has " + std::to_string(layout.volumeCount) +
                               (layout.volumeCount == 1 ? " volume (index 0)" : " volumes (0 to " + std::to_string(layout.volumeCount - 1) + ")"));
    layout.volumeIndex = std::max<int64_t>(volumeIndex, 0);
    return Ok{};
}

namespace {

/// Largest dims we accept: each axis below 2^31 and the whole volume below 2^62 bytes.
constexpr int64_t kMaxAxis = (int64_t(1) << 31) - 1;

}  // namespace

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}
std::string trimmed(std::string s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    return s.substr(b);
}

/// Whitespace-separated tokens, each read by @p parse (nullopt for a bad one); nullopt if any is bad.
template <typename T, typename Parse>
std::optional<std::vector<T>> parseTokens(const std::string& text, Parse parse) {
    std::istringstream in(text);
    std::vector<T> values;
    std::string token;
    while (in >> token) {
        const std::optional<T> v = parse(token);
        if (!v) return std::nullopt;
        values.push_back(*v);
    }
    return values;
}

/// Whitespace-separated numbers, all of them finite; nullopt on anything else.
std::optional<std::vector<double>> parseNumbers(const std::string& text) {
    return parseTokens<double>(text, [](const std::string& token) -> std::optional<double> {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
        return v;
    });
}

/// Whitespace-separated integers (dims); nullopt on anything that is not an integer.
std::optional<std::vector<int64_t>> parseIntegers(const std::string& text) {
    return parseTokens<int64_t>(text, [](const std::string& token) -> std::optional<int64_t> {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(token.c_str(), &end, 10);
        if (end == token.c_str() || *end != '\0' || errno == ERANGE) return std::nullopt;
        return v;
    });
}

/// Dims must be positive and addressable; the message names the offending axis.
Status checkDims(const std::vector<int64_t>& dims) {
    for (std::size_t a = 0; a < dims.size(); ++a) {
        if (dims[a] <= 0) return Status::failure("dims must be positive (axis " + std::to_string(a) + " has " + std::to_string(dims[a]) + ")");
        if (dims[a] > kMaxAxis) return Status::failure("dims are too large (axis " + std::to_string(a) + " has " + std::to_string(dims[a]) + ")");
    }
    uint64_t count = 1;
    for (auto d : dims) {
        if (count > (uint64_t(1) << 59) / static_cast<uint64_t>(d)) return Status::failure("dims are too large to address");
        count *= static_cast<uint64_t>(d);
    }
    return Ok{};
}

/// Spacing, origin and direction columns checked and normalised the way readVolume does.
Status finishGeometry(RawVolumeLayout& layout, const std::array<Vec3d, 3>& axes, const Vec3d& origin) {
    for (int a = 0; a < 3; ++a) {
        const double s = geom::norm(axes[static_cast<std::size_t>(a)]);
        if (!std::isfinite(s) || s <= 0) {
            char buffer[128];
            std::snprintf(buffer, sizeof buffer, "spacing %g along axis %d is invalid (must be finite and positive)", s, a);
            return Status::failure(buffer);
        }
        layout.geometry.spacingMm[static_cast<std::size_t>(a)] = s;
        layout.geometry.direction.setColumn(a, axes[static_cast<std::size_t>(a)] / s);
    }
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(origin[a])) return Status::failure("origin is not finite");
    if (std::abs(layout.geometry.direction.determinant()) < 1e-6) return Status::failure("direction matrix is singular");
    layout.geometry.originMm = origin;
    return Ok{};
}

ScalarType scalarTypeOf(RawSampleType t) {
    switch (t) {
    case RawSampleType::UInt8: return ScalarType::UInt8;
    case RawSampleType::Int16: return ScalarType::Int16;
    case RawSampleType::UInt16: return ScalarType::UInt16;
    case RawSampleType::Int32: return ScalarType::Int32;
    case RawSampleType::Float32: return ScalarType::Float32;
    case RawSampleType::Float64: return ScalarType::Float64;
    case RawSampleType::Int8: return ScalarType::Int16;
    case RawSampleType::UInt32: return ScalarType::Float64;
    }
    return ScalarType::UInt8;
}

HeaderText readHeaderLines(const fs::path& path, uint64_t maxBytes, bool stopAtBlankLine) {
    HeaderText text;
    std::ifstream in(path, std::ios::binary);
    std::string line;
    uint64_t offset = 0;
    while (offset < maxBytes && std::getline(in, line)) {
        offset += line.size() + 1;
        if (line.find('\0') != std::string::npos) {
            text.sawBinary = true;
            break;
        }
        if (!line.empty() && line.back() == '\r') line.pop_back();
        text.lines.push_back(line);
        text.lineEnds.push_back(offset);
        if (stopAtBlankLine && line.empty()) break;
    }
    return text;
}

uint64_t fileSize(const fs::path& p) {
    std::error_code ec;
    const auto s = fs::file_size(p, ec);
    return ec ? 0 : static_cast<uint64_t>(s);
}

/// The data file must hold every voxel after the offset.
Status checkDataSize(const RawVolumeLayout& layout) {
    const uint64_t need = layout.sliceFileBytes() * static_cast<uint64_t>(layout.dims[2]);
    std::error_code ec;
    if (!fs::is_regular_file(layout.dataFile, ec)) return Status::failure("its data file " + layout.dataFile.string() + " does not exist");
    const uint64_t have = fileSize(layout.dataFile);
    if (have < layout.dataOffset + need)
        return Status::failure("truncated: the header promises " + formatBytes(need) + " of voxels but the file holds " +
                               formatBytes(have > layout.dataOffset ? have - layout.dataOffset : 0));
    return Ok{};
}

namespace {

template <class From, class To>
void convertSamples(const unsigned char* src, To* dst, std::size_t n, bool swap, bool scaled, double slope, double intercept) {
    for (std::size_t i = 0; i < n; ++i) {
        From v;
        std::memcpy(&v, src + i * sizeof(From), sizeof(From));
        if (swap) {
            auto* b = reinterpret_cast<unsigned char*>(&v);
            std::reverse(b, b + sizeof v);
        }
        if (scaled) dst[i] = static_cast<To>(static_cast<double>(v) * slope + intercept);
        else dst[i] = static_cast<To>(v);
    }
}

/// Exactly n bytes at offset, or the count read before the end of the file; -1 on an I/O error.
int64_t preadFully(int fd, void* into, uint64_t n, uint64_t offset) {
    uint64_t done = 0;
    auto* p = static_cast<unsigned char*>(into);
    while (done < n) {
        const auto want = static_cast<std::size_t>(std::min<uint64_t>(n - done, 1u << 30));
        const ssize_t got = ::pread(fd, p + done, want, static_cast<off_t>(offset + done));
        if (got < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        if (got == 0) break;
        done += static_cast<uint64_t>(got);
    }
    return static_cast<int64_t>(done);
}

}  // namespace

}  // namespace detail

Result<RawVolumeLayout> readRawVolumeLayout(const fs::path& path, int volumeIndex) {
    using R = Result<RawVolumeLayout>;
    const std::string where = path.string();
    std::error_code ec;
    if (!fs::exists(path, ec)) return R::failure("no such file", where);
    if (!fs::is_regular_file(path, ec)) return R::failure("not a regular file (a DICOM folder cannot be streamed)", where);
    if (fs::file_size(path, ec) == 0) return R::failure("empty file", where);
    const std::string name = detail::lower(path.filename().string());
    if (detail::endsWith(name, ".nii.gz") || detail::endsWith(name, ".hdr.gz") || detail::endsWith(name, ".img.gz"))
        return R::failure("compressed NIfTI (.nii.gz) cannot be streamed from disk; decompress it to .nii first", where);
    auto format = volumeFormatFromPath(path);
    if (!format) return R::failureFrom(format);
    switch (*format) {
    case VolumeFormat::Nifti: return detail::parseNifti(path, volumeIndex);
    case VolumeFormat::Nrrd: return detail::parseNrrd(path, volumeIndex);
    case VolumeFormat::MetaImage: return detail::parseMetaImage(path, volumeIndex);
    case VolumeFormat::DicomSeries: break;
    }
    return R::failure("DICOM series cannot be streamed from disk (read them in memory)", where);
}

Status readRawSlices(const RawVolumeLayout& layout, int64_t firstSlice, int64_t sliceCount, void* into, std::vector<unsigned char>& fileBuffer) {
    ISOLAB_CHECK(firstSlice >= 0 && sliceCount >= 0 && firstSlice + sliceCount <= layout.dims[2]);
    const std::string where = layout.dataFile.string();
    const int fd = ::open(layout.dataFile.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return Status::failure(std::string("cannot open: ") + std::strerror(errno), where);
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    const uint64_t sliceFile = layout.sliceFileBytes(), sliceMemory = layout.sliceMemoryBytes();
    const bool convert = layout.needsConversion();
    constexpr bool hostBigEndian = std::endian::native == std::endian::big;
    const bool swap = bytesPerSample(layout.sampleType) > 1 && layout.bigEndian != hostBigEndian;
    if (convert) fileBuffer.resize(static_cast<std::size_t>(sliceFile));
    // Without conversion all slices come in one read; with it, one slice at a time through the buffer.
    const int64_t perRead = convert ? 1 : sliceCount;
    for (int64_t k = 0; k < sliceCount; k += perRead) {
        const int64_t n = std::min(perRead, sliceCount - k);
        const uint64_t bytes = sliceFile * static_cast<uint64_t>(n);
        const uint64_t offset = layout.dataOffset + sliceFile * static_cast<uint64_t>(firstSlice + k);
        void* target = convert ? fileBuffer.data() : static_cast<unsigned char*>(into) + sliceMemory * static_cast<uint64_t>(k);
        const int64_t got = detail::preadFully(fd, target, bytes, offset);
        if (got < 0) return Status::failure("read error at slice " + std::to_string(firstSlice + k) + ": " + std::strerror(errno), where);
        if (static_cast<uint64_t>(got) != bytes) {
            const int64_t complete = firstSlice + k + static_cast<int64_t>(static_cast<uint64_t>(got) / sliceFile);
            return Status::failure("truncated: the file ends in slice " + std::to_string(complete) + " of " + std::to_string(layout.dims[2]) +
                                       " (the header promises " + formatBytes(sliceFile * static_cast<uint64_t>(layout.dims[2])) + " of voxels)",
                                   where);
        }
        if (!convert) continue;
        const auto count = static_cast<std::size_t>(layout.sliceVoxels());
        auto* dst = static_cast<unsigned char*>(into) + sliceMemory * static_cast<uint64_t>(k);
        auto run = [&](auto* out) {
            const unsigned char* src = fileBuffer.data();
            const bool s = layout.scaled;
            const double a = layout.slope, b = layout.intercept;
            switch (layout.sampleType) {
            case RawSampleType::UInt8: detail::convertSamples<uint8_t>(src, out, count, false, s, a, b); break;
            case RawSampleType::Int8: detail::convertSamples<int8_t>(src, out, count, false, s, a, b); break;
            case RawSampleType::Int16: detail::convertSamples<int16_t>(src, out, count, swap, s, a, b); break;
            case RawSampleType::UInt16: detail::convertSamples<uint16_t>(src, out, count, swap, s, a, b); break;
            case RawSampleType::Int32: detail::convertSamples<int32_t>(src, out, count, swap, s, a, b); break;
            case RawSampleType::UInt32: detail::convertSamples<uint32_t>(src, out, count, swap, s, a, b); break;
            case RawSampleType::Float32: detail::convertSamples<float>(src, out, count, swap, s, a, b); break;
            case RawSampleType::Float64: detail::convertSamples<double>(src, out, count, swap, s, a, b); break;
            }
        };
        switch (layout.volumeType) {
        case ScalarType::UInt8: run(reinterpret_cast<uint8_t*>(dst)); break;
        case ScalarType::Int16: run(reinterpret_cast<int16_t*>(dst)); break;
        case ScalarType::UInt16: run(reinterpret_cast<uint16_t*>(dst)); break;
        case ScalarType::Int32: run(reinterpret_cast<int32_t*>(dst)); break;
        case ScalarType::Float32: run(reinterpret_cast<float*>(dst)); break;
        case ScalarType::Float64: run(reinterpret_cast<double*>(dst)); break;
        }
    }
    return Ok{};
}

Result<Volume> readRawSlab(const RawVolumeLayout& layout, int64_t firstSlice, int64_t sliceCount, const MemoryBudget& budget) {
    if (firstSlice < 0 || sliceCount < 1 || firstSlice + sliceCount > layout.dims[2])
        return Result<Volume>::failure("slices [" + std::to_string(firstSlice) + ", " + std::to_string(firstSlice + sliceCount) +
                                           ") are outside the volume's " + std::to_string(layout.dims[2]) + " slices",
                                       layout.headerFile.string());
    auto slab = Volume::allocate({layout.dims[0], layout.dims[1], sliceCount}, layout.volumeType, budget);
    if (!slab) return Result<Volume>::failure(slab.errorText(), layout.headerFile.string());
    std::vector<unsigned char> buffer;
    if (auto ok = readRawSlices(layout, firstSlice, sliceCount, slab->data(), buffer); !ok) return Result<Volume>::failureFrom(ok);
    slab->geometry = layout.geometry;
    slab->geometry.originMm = layout.geometry.slicePosition(firstSlice, layout.dims[2]);
    return slab;
}

}  // namespace isolab::volume
