// Uncompressed volume files, read a run of slices at a time. NRRD (teem's format description,
// https://teem.sourceforge.net/nrrd/format.html) and MetaImage (ITK's metaio) headers are parsed
// here; NIfTI-1/-2 and Analyze use our own header reader (io/NiftiFile) for the layout and the
// sform/qform/method-1 → LPS geometry, exactly as readVolume does, so that streamed and in-core loads
// agree. The NRRD header geometry (nrrdHeaderLayout) is also what readVolume uses for NRRD. Slices are read with pread (no shared file position, no mapping of the whole file).
#include "isolab/volume/RawVolumeFile.h"
#include "io/FileNames.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>

#include "io/ItkImageIO.h"
#include "io/NiftiFile.h"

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
namespace {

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

using R = Result<RawVolumeLayout>;

/// Largest dims we accept: each axis below 2^31 and the whole volume below 2^62 bytes.
constexpr int64_t kMaxAxis = (int64_t(1) << 31) - 1;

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

/// Whitespace-separated numbers, all of them finite; nullopt on anything else.
std::optional<std::vector<double>> parseNumbers(const std::string& text) {
    std::istringstream in(text);
    std::vector<double> values;
    std::string token;
    while (in >> token) {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
        values.push_back(v);
    }
    return values;
}

/// Whitespace-separated integers (dims); nullopt on anything that is not an integer.
std::optional<std::vector<int64_t>> parseIntegers(const std::string& text) {
    std::istringstream in(text);
    std::vector<int64_t> values;
    std::string token;
    while (in >> token) {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(token.c_str(), &end, 10);
        if (end == token.c_str() || *end != '\0' || errno == ERANGE) return std::nullopt;
        values.push_back(v);
    }
    return values;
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

std::optional<RawSampleType> nrrdType(const std::string& name) {
    static const std::map<std::string, RawSampleType> types{
        {"uchar", RawSampleType::UInt8},        {"unsigned char", RawSampleType::UInt8},  {"uint8", RawSampleType::UInt8},
        {"uint8_t", RawSampleType::UInt8},      {"short", RawSampleType::Int16},          {"short int", RawSampleType::Int16},
        {"signed short", RawSampleType::Int16}, {"signed short int", RawSampleType::Int16}, {"int16", RawSampleType::Int16},
        {"int16_t", RawSampleType::Int16},      {"ushort", RawSampleType::UInt16},        {"unsigned short", RawSampleType::UInt16},
        {"unsigned short int", RawSampleType::UInt16}, {"uint16", RawSampleType::UInt16}, {"uint16_t", RawSampleType::UInt16},
        {"int", RawSampleType::Int32},          {"signed int", RawSampleType::Int32},     {"int32", RawSampleType::Int32},
        {"int32_t", RawSampleType::Int32},      {"float", RawSampleType::Float32},        {"double", RawSampleType::Float64}};
    const auto it = types.find(name);
    if (it == types.end()) return std::nullopt;
    return it->second;
}

std::optional<RawSampleType> metaType(const std::string& name) {
    static const std::map<std::string, RawSampleType> types{{"MET_UCHAR", RawSampleType::UInt8},  {"MET_SHORT", RawSampleType::Int16},
                                                            {"MET_USHORT", RawSampleType::UInt16}, {"MET_INT", RawSampleType::Int32},
                                                            {"MET_FLOAT", RawSampleType::Float32}, {"MET_DOUBLE", RawSampleType::Float64}};
    const auto it = types.find(name);
    if (it == types.end()) return std::nullopt;
    return it->second;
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

/// A text header's lines, read up to maxBytes; stops at the first NUL (binary data).
struct HeaderText {
    std::vector<std::string> lines;
    std::vector<uint64_t> lineEnds;  ///< byte offset just past each line's newline
    bool sawBinary = false;
};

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

/// Offset after `lines` newlines from `start` in a data file (NRRD "line skip").
std::optional<uint64_t> skipLines(const fs::path& file, uint64_t start, int64_t lines) {
    std::ifstream in(file, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(start));
    uint64_t offset = start;
    for (int64_t l = 0; l < lines; ++l) {
        std::string skipped;
        if (!std::getline(in, skipped)) return std::nullopt;
        offset += skipped.size() + 1;
    }
    return offset;
}

/// NRRD "space" (teem's format description, "space:"): the signs that take its axes to LPS, or a
/// failure for spaces with no such map. Non-anatomical 3-D spaces are read as LPS, with a warning.
struct NrrdSpace {
    std::array<double, 3> toLps{1, 1, 1};
    std::string name;
    std::string warning;
};
Result<NrrdSpace> nrrdSpace(const std::string& field) {
    const std::string s = lower(trimmed(field));
    NrrdSpace space;
    space.name = s;
    if (s == "left-posterior-superior" || s == "lps") space.toLps = {1, 1, 1};
    else if (s == "right-anterior-superior" || s == "ras") space.toLps = {-1, -1, 1};
    else if (s == "left-anterior-superior" || s == "las") space.toLps = {1, -1, 1};  // A → P only
    else if (s == "scanner-xyz" || s == "3d-right-handed" || s == "3drh")
        space.warning = "NRRD space '" + trimmed(field) + "' is not anatomical: its x, y, z are read as LPS (as ITK does), so the patient orientation is unknown";
    else if (s == "3d-left-handed" || s == "3dlh")
        return Result<NrrdSpace>::failure("NRRD space '" + trimmed(field) + "' is left-handed: it cannot be placed in patient (LPS) coordinates without mirroring");
    else
        return Result<NrrdSpace>::failure("NRRD space '" + trimmed(field) +
                                          "' is not supported (left-posterior-superior, right-anterior-superior, left-anterior-superior, "
                                          "scanner-xyz, 3D-right-handed are)");
    return space;
}

/// The fields of a NRRD header and where it ends.
struct NrrdFields {
    std::map<std::string, std::string> fields;
    bool blankLine = false;
    uint64_t headerEnd = 0;  ///< byte offset just past the blank line (attached data)
    std::optional<std::string> get(const char* name) const {
        const auto it = fields.find(name);
        if (it == fields.end()) return std::nullopt;
        return it->second;
    }
};

Result<NrrdFields> readNrrdFields(const fs::path& path) {
    using F = Result<NrrdFields>;
    const std::string where = path.string();
    const HeaderText text = readHeaderLines(path, 1u << 20, true);
    if (text.lines.empty() || text.lines[0].rfind("NRRD000", 0) != 0 || text.lines[0].size() != 8 || text.lines[0][7] < '1' ||
        text.lines[0][7] > '5')
        return F::failure("not a NRRD file (the first line is not NRRD0001..NRRD0005)", where);
    NrrdFields f;
    for (std::size_t l = 1; l < text.lines.size(); ++l) {
        const std::string& line = text.lines[l];
        if (line.empty()) {
            f.blankLine = true;
            f.headerEnd = text.lineEnds[l];
            break;
        }
        if (line[0] == '#') continue;
        if (line.find(":=") != std::string::npos) continue;  // key/value pairs carry no layout
        const auto colon = line.find(": ");
        if (colon == std::string::npos) return F::failure("malformed NRRD header line " + std::to_string(l + 1) + ": '" + line.substr(0, 60) + "'", where);
        f.fields[lower(trimmed(line.substr(0, colon)))] = trimmed(line.substr(colon + 2));
    }
    if (text.sawBinary && !f.blankLine) return F::failure("malformed NRRD header (binary bytes before the blank line that ends it)", where);
    return f;
}

/// Dims, sample type, byte order, volume count and geometry of a NRRD header, any encoding. The
/// LPS position of sample (i, j, k) is toLps ⊙ (space origin + i·dir_i + j·dir_j + k·dir_k).
/// A 4-D file holds volumes along its last axis (space direction "none"); volumeIndex picks one.
R nrrdHeaderLayout(const fs::path& path, const NrrdFields& f, int volumeIndex) {
    const std::string where = path.string();
    auto field = [&](const char* name) { return f.get(name); };
    RawVolumeLayout layout;
    layout.headerFile = path;
    layout.dataFile = path;
    layout.format = VolumeFormat::Nrrd;
    const auto dimension = field("dimension");
    if (!dimension) return R::failure("the NRRD header has no 'dimension' field", where);
    const auto nd = parseIntegers(*dimension);
    if (!nd || nd->size() != 1) return R::failure("invalid NRRD dimension '" + *dimension + "'", where);
    const int64_t n = (*nd)[0];
    if (n < 2 || n > 4) return R::failure("NRRD dimension " + std::to_string(n) + ": only 2-D images, 3-D volumes and 4-D series of them are supported", where);
    const auto sizesText = field("sizes");
    if (!sizesText) return R::failure("the NRRD header has no 'sizes' field", where);
    const auto sizes = parseIntegers(*sizesText);
    if (!sizes || static_cast<int64_t>(sizes->size()) != n)
        return R::failure("NRRD sizes '" + *sizesText + "' do not give " + std::to_string(n) + " integers", where);
    // A 2-D image is one slice: k has one sample, its direction the normal of the image plane.
    std::vector<int64_t> dims3 = *sizes;
    if (n == 2) dims3.push_back(1);
    if (auto ok = checkDims(dims3); !ok) return R::failure(ok.errorText(), where);
    layout.dims = {dims3[0], dims3[1], dims3[2]};
    layout.volumeCount = n == 4 ? (*sizes)[3] : 1;

    const auto typeText = field("type");
    if (!typeText) return R::failure("the NRRD header has no 'type' field", where);
    const auto type = nrrdType(lower(*typeText));
    if (!type)
        return R::failure("NRRD type '" + *typeText + "' is not supported (uchar, short, ushort, int, float, double are)", where);
    layout.sampleType = *type;
    layout.volumeType = scalarTypeOf(*type);
    if (bytesPerSample(layout.sampleType) > 1) {
        const std::string endian = lower(field("endian").value_or(""));
        if (endian == "big") layout.bigEndian = true;
        else if (endian == "little") layout.bigEndian = false;
        else if (!endian.empty()) return R::failure("NRRD endian '" + endian + "' is neither little nor big", where);
    }

    // Geometry: space directions (+ space origin) in a named space, or per-axis spacings.
    std::array<Vec3d, 3> axes{Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}};
    Vec3d origin{0, 0, 0};
    NrrdSpace space;
    const auto spaceField = field("space");
    if (spaceField) {
        auto s = nrrdSpace(*spaceField);
        if (!s) return R::failure(s.errorText(), where);
        space = *s;
    } else if (const auto spaceDimension = field("space dimension"); spaceDimension) {
        if (trimmed(*spaceDimension) != "3") return R::failure("NRRD space dimension " + *spaceDimension + ": only 3 is supported", where);
        space.warning = "NRRD 'space dimension: 3' names no space: its x, y, z are read as LPS (as ITK does), so the patient orientation is unknown";
    }
    auto parseVector = [](std::string t) -> std::optional<Vec3d> {
        t = trimmed(t);
        if (t.size() < 2 || t.front() != '(' || t.back() != ')') return std::nullopt;
        std::replace(t.begin(), t.end(), ',', ' ');
        const auto v = parseNumbers(t.substr(1, t.size() - 2));
        if (!v || v->size() != 3) return std::nullopt;
        return Vec3d{v->at(0), v->at(1), v->at(2)};
    };
    const auto& flip = space.toLps;
    if (const auto directions = field("space directions")) {
        std::istringstream in(*directions);
        std::string token;
        int64_t a = 0;
        while (in >> token) {
            if (a >= n) return R::failure("NRRD space directions hold more than " + std::to_string(n) + " entries", where);
            if (lower(token) == "none") {
                if (a != 3) return R::failure("NRRD space direction " + std::to_string(a) + " is 'none': only the last axis of a 4-D file may be non-spatial", where);
                ++a;
                continue;
            }
            if (a == 3) return R::failure("the 4th NRRD axis has a space direction: a 4-D file must hold 3-D volumes along its last axis ('none')", where);
            const auto v = parseVector(token);
            if (!v) return R::failure("NRRD space direction '" + token + "' is not a vector (x,y,z) of finite numbers", where);
            axes[static_cast<std::size_t>(a++)] = Vec3d{v->x * flip[0], v->y * flip[1], v->z * flip[2]};
        }
        if (a != n) return R::failure("NRRD space directions need " + std::to_string(n) + " vectors ('none' for a non-spatial 4th axis)", where);
        if (n == 2) {
            // The slice's normal (right-handed with the two image axes), 1 mm.
            const Vec3d normal = geom::cross(axes[0], axes[1]);
            if (!(geom::norm(normal) > 0)) return R::failure("the NRRD space directions of the 2-D image are parallel", where);
            axes[2] = normal / geom::norm(normal);
            layout.warnings.push_back("2-D NRRD image: one slice, placed in patient space by its space directions");
        }
        if (const auto originText = field("space origin")) {
            const auto v = parseVector(*originText);
            if (!v) return R::failure("NRRD space origin '" + *originText + "' is not a vector (x,y,z) of finite numbers", where);
            origin = Vec3d{v->x * flip[0], v->y * flip[1], v->z * flip[2]};
        }
        layout.orientationSource = "space directions (" + (space.name.empty() ? std::string("space dimension 3") : space.name) + ")";
        if (!space.warning.empty()) layout.warnings.push_back(space.warning);
    } else {
        if (const auto spacings = field("spacings")) {
            auto text = *spacings;
            if (n == 4) {  // the 4th (non-spatial) axis may say nan
                std::istringstream in(text);
                std::string a, b, c;
                in >> a >> b >> c;
                text = a + " " + b + " " + c;
            }
            const auto v = parseNumbers(text);
            const std::size_t spatial = n == 2 ? 2 : 3;
            if (!v || v->size() != spatial)
                return R::failure("NRRD spacings '" + *spacings + "' do not give " + std::to_string(spatial) + " finite numbers", where);
            for (std::size_t a = 0; a < spatial; ++a) axes[a] = axes[a] * (*v)[a];
        }
        layout.orientationSource = "none (NRRD spacings)";
        layout.warnings.push_back("the NRRD header has no space directions: the orientation is unknown (axes read as LPS x, y, z, origin 0)");
    }
    if (auto ok = finishGeometry(layout, axes, origin); !ok) return R::failure(ok.errorText(), where);

    if (auto chosen = chooseVolume(layout, volumeIndex); !chosen) return R::failure(chosen.errorText(), where);
    return layout;
}

R parseNrrd(const fs::path& path, int volumeIndex) {
    const std::string where = path.string();
    auto fields = readNrrdFields(path);
    if (!fields) return R::failureFrom(fields);
    auto field = [&](const char* name) { return fields->get(name); };
    const std::string encoding = lower(field("encoding").value_or(""));
    if (encoding.empty()) return R::failure("the NRRD header has no 'encoding' field", where);
    if (encoding != "raw")
        return R::failure("NRRD encoding '" + encoding + "' cannot be streamed from disk (only raw can; re-save it uncompressed, e.g. unu save -e raw)", where);
    auto parsed = nrrdHeaderLayout(path, *fields, volumeIndex);
    if (!parsed) return parsed;
    RawVolumeLayout layout = std::move(*parsed);
    if (bytesPerSample(layout.sampleType) > 1 && !field("endian"))
        return R::failure("the NRRD header has no 'endian' field (needed for multi-byte samples)", where);

    // Where the voxels are.
    int64_t lineSkip = 0, byteSkip = 0;
    if (const auto t = field("line skip")) {
        const auto v = parseIntegers(*t);
        if (!v || v->size() != 1 || (*v)[0] < 0) return R::failure("invalid NRRD line skip '" + *t + "'", where);
        lineSkip = (*v)[0];
    }
    if (const auto t = field("byte skip")) {
        const auto v = parseIntegers(*t);
        if (!v || v->size() != 1 || (*v)[0] < -1) return R::failure("invalid NRRD byte skip '" + *t + "'", where);
        byteSkip = (*v)[0];
    }
    auto dataFile = field("data file");
    if (!dataFile) dataFile = field("datafile");
    uint64_t start = 0;
    if (dataFile) {
        const std::string d = trimmed(*dataFile);
        if (d.rfind("LIST", 0) == 0 || d.find('%') != std::string::npos || d.find(' ') != std::string::npos)
            return R::failure("NRRD data split over several files ('data file: " + d + "') cannot be streamed", where);
        const fs::path p(d);
        layout.dataFile = p.is_absolute() ? p : path.parent_path() / p;
    } else {
        if (!fields->blankLine) return R::failure("truncated: the NRRD header has no blank line before the voxels", where);
        layout.dataFile = path;
        start = fields->headerEnd;
    }
    if (lineSkip > 0) {
        const auto after = skipLines(layout.dataFile, start, lineSkip);
        if (!after) return R::failure("truncated: the data file ends within its 'line skip' lines", where);
        start = *after;
    }
    const uint64_t volumeBytes = layout.sliceFileBytes() * static_cast<uint64_t>(layout.dims[2]);
    const uint64_t need = volumeBytes * static_cast<uint64_t>(layout.volumeCount);
    if (byteSkip == -1) {
        const uint64_t size = fileSize(layout.dataFile);
        if (size < start + need) return R::failure("truncated: the data file is smaller than the " + formatBytes(need) + " of voxels the header promises", where);
        start = size - need;
    } else {
        start += static_cast<uint64_t>(byteSkip);
    }
    layout.dataOffset = start + volumeBytes * static_cast<uint64_t>(layout.volumeIndex);
    if (auto ok = checkDataSize(layout); !ok) return R::failure(ok.errorText(), where);
    if (fileSize(layout.dataFile) < start + need)
        return R::failure("truncated: the header promises " + std::to_string(layout.volumeCount) + " volumes (" + formatBytes(need) +
                              ") but the file holds " + formatBytes(fileSize(layout.dataFile) - std::min(fileSize(layout.dataFile), start)),
                          where);
    return layout;
}

R parseMetaImage(const fs::path& path, int volumeIndex) {
    const std::string where = path.string();
    const HeaderText text = readHeaderLines(path, 1u << 20, false);
    std::map<std::string, std::string> fields;
    std::optional<uint64_t> localStart;
    for (std::size_t l = 0; l < text.lines.size(); ++l) {
        const std::string& line = text.lines[l];
        if (trimmed(line).empty()) continue;
        const auto eq = line.find('=');
        if (eq == std::string::npos) return R::failure("not a MetaImage header (line " + std::to_string(l + 1) + " is not 'Key = Value')", where);
        const std::string key = trimmed(line.substr(0, eq));
        const std::string value = trimmed(line.substr(eq + 1));
        fields[key] = value;
        if (key == "ElementDataFile") {  // always the last field; the voxels may follow
            localStart = text.lineEnds[l];
            break;
        }
    }
    auto field = [&](const char* name) -> std::optional<std::string> {
        const auto it = fields.find(name);
        if (it == fields.end()) return std::nullopt;
        return it->second;
    };
    if (!field("ElementDataFile") || !(field("ObjectType") || field("NDims")))
        return R::failure("not a MetaImage header (no ObjectType/NDims or no ElementDataFile)", where);

    RawVolumeLayout layout;
    layout.headerFile = path;
    layout.format = VolumeFormat::MetaImage;
    if (const auto o = field("ObjectType"); o && *o != "Image") return R::failure("MetaImage ObjectType '" + *o + "' is not an Image", where);
    const auto ndText = field("NDims");
    if (!ndText) return R::failure("the MetaImage header has no NDims", where);
    const auto nd = parseIntegers(*ndText);
    if (!nd || nd->size() != 1) return R::failure("invalid MetaImage NDims '" + *ndText + "'", where);
    const int64_t n = (*nd)[0];
    if (n != 3 && n != 4) return R::failure("MetaImage NDims " + std::to_string(n) + ": only 3-D volumes (and 4-D series of them) can be streamed", where);
    const auto un = static_cast<std::size_t>(n);
    const auto dimText = field("DimSize");
    if (!dimText) return R::failure("the MetaImage header has no DimSize", where);
    const auto dims = parseIntegers(*dimText);
    if (!dims || dims->size() != un) return R::failure("MetaImage DimSize '" + *dimText + "' does not give " + std::to_string(n) + " integers", where);
    if (auto ok = checkDims(*dims); !ok) return R::failure(ok.errorText(), where);
    layout.dims = {(*dims)[0], (*dims)[1], (*dims)[2]};
    layout.volumeCount = n == 4 ? (*dims)[3] : 1;
    const auto typeText = field("ElementType");
    if (!typeText) return R::failure("the MetaImage header has no ElementType", where);
    const auto type = metaType(*typeText);
    if (!type)
        return R::failure("MetaImage ElementType '" + *typeText + "' is not supported (MET_UCHAR, MET_SHORT, MET_USHORT, MET_INT, MET_FLOAT, MET_DOUBLE are)", where);
    layout.sampleType = *type;
    layout.volumeType = scalarTypeOf(*type);
    if (const auto c = field("ElementNumberOfChannels"); c && trimmed(*c) != "1")
        return R::failure("MetaImage with " + *c + " channels per voxel: only scalar volumes are supported", where);
    auto isTrue = [](const std::optional<std::string>& v) { return v && (lower(*v) == "true" || *v == "1"); };
    if (isTrue(field("CompressedData")))
        return R::failure("compressed MetaImage (CompressedData = True) cannot be streamed from disk; re-save it uncompressed", where);
    layout.bigEndian = isTrue(field("BinaryDataByteOrderMSB")) || isTrue(field("ElementByteOrderMSB"));

    std::array<Vec3d, 3> axes{Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}};
    if (auto m = field("TransformMatrix") ? field("TransformMatrix") : field("Rotation") ? field("Rotation") : field("Orientation")) {
        const auto v = parseNumbers(*m);
        if (!v || v->size() != un * un)
            return R::failure("MetaImage TransformMatrix '" + *m + "' does not give " + std::to_string(n * n) + " finite numbers", where);
        // metaio stores the direction of axis a as elements n·a..n·a+n-1 (ITK's MetaImageIO reads it so);
        // a 4-D file's spatial part is the upper-left 3×3.
        for (std::size_t a = 0; a < 3; ++a) axes[a] = Vec3d{(*v)[un * a], (*v)[un * a + 1], (*v)[un * a + 2]};
        layout.orientationSource = "TransformMatrix";
    }
    std::array<double, 3> spacing{1, 1, 1};
    if (auto s = field("ElementSpacing") ? field("ElementSpacing") : field("ElementSize")) {
        const auto v = parseNumbers(*s);
        if (!v || v->size() != un) return R::failure("MetaImage ElementSpacing '" + *s + "' does not give " + std::to_string(n) + " finite numbers", where);
        for (std::size_t a = 0; a < 3; ++a) {
            if (!((*v)[a] > 0)) {
                char buffer[128];
                std::snprintf(buffer, sizeof buffer, "spacing %g along axis %zu is invalid (must be finite and positive)", (*v)[a], a);
                return R::failure(buffer, where);
            }
            spacing[a] = (*v)[a];
        }
    }
    for (std::size_t a = 0; a < 3; ++a) {
        const double length = geom::norm(axes[a]);
        if (!(length > 0)) return R::failure("direction matrix is singular", where);
        axes[a] = axes[a] * (spacing[a] / length);
    }
    Vec3d origin{0, 0, 0};
    if (auto o = field("Offset") ? field("Offset") : field("Origin") ? field("Origin") : field("Position")) {
        const auto v = parseNumbers(*o);
        if (!v || v->size() != un) return R::failure("MetaImage Offset '" + *o + "' does not give " + std::to_string(n) + " finite numbers", where);
        origin = Vec3d{(*v)[0], (*v)[1], (*v)[2]};
    }
    if (auto ok = finishGeometry(layout, axes, origin); !ok) return R::failure(ok.errorText(), where);

    const std::string dataFile = *field("ElementDataFile");
    int64_t headerSize = 0;
    if (const auto h = field("HeaderSize")) {
        const auto v = parseIntegers(*h);
        if (!v || v->size() != 1 || (*v)[0] < -1) return R::failure("invalid MetaImage HeaderSize '" + *h + "'", where);
        headerSize = (*v)[0];
    }
    if (auto chosen = chooseVolume(layout, volumeIndex); !chosen) return R::failure(chosen.errorText(), where);
    const uint64_t volumeBytes = layout.sliceFileBytes() * static_cast<uint64_t>(layout.dims[2]);
    const uint64_t need = volumeBytes * static_cast<uint64_t>(layout.volumeCount);
    if (lower(dataFile) == "local") {
        layout.dataFile = path;
        layout.dataOffset = *localStart;
    } else {
        if (dataFile.rfind("LIST", 0) == 0 || dataFile.find('%') != std::string::npos || dataFile.find(' ') != std::string::npos)
            return R::failure("MetaImage data split over several files ('ElementDataFile = " + dataFile + "') cannot be streamed", where);
        const fs::path p(dataFile);
        layout.dataFile = p.is_absolute() ? p : path.parent_path() / p;
        if (headerSize == -1) {
            const uint64_t size = fileSize(layout.dataFile);
            if (size < need) return R::failure("truncated: data file " + layout.dataFile.filename().string() + " is smaller than the " + formatBytes(need) + " of voxels the header promises", where);
            layout.dataOffset = size - need;
        } else {
            layout.dataOffset = static_cast<uint64_t>(headerSize);
        }
    }
    if (fileSize(layout.dataFile) < layout.dataOffset + need)
        return R::failure("truncated: the header promises " + formatBytes(need) + " of voxels but the file holds " +
                              formatBytes(fileSize(layout.dataFile) - std::min(fileSize(layout.dataFile), layout.dataOffset)),
                          where);
    layout.dataOffset += volumeBytes * static_cast<uint64_t>(layout.volumeIndex);
    if (auto ok = checkDataSize(layout); !ok) return R::failure(ok.errorText(), where);
    return layout;
}

std::optional<RawSampleType> niftiSampleType(int16_t datatype) {
    switch (datatype) {
    case 2: return RawSampleType::UInt8;
    case 4: return RawSampleType::Int16;
    case 8: return RawSampleType::Int32;
    case 16: return RawSampleType::Float32;
    case 64: return RawSampleType::Float64;
    case 256: return RawSampleType::Int8;
    case 512: return RawSampleType::UInt16;
    case 768: return RawSampleType::UInt32;
    default: return std::nullopt;
    }
}

R parseNifti(const fs::path& path, int volumeIndex) {
    const std::string where = path.string();
    auto header = readNiftiHeader(path);
    if (!header) return R::failureFrom(header);
    {
        std::ifstream in(header->dataFile, std::ios::binary);
        unsigned char magic[2] = {0, 0};
        in.read(reinterpret_cast<char*>(magic), 2);
        if (magic[0] == 0x1f && magic[1] == 0x8b)
            return R::failure("compressed NIfTI (.nii.gz, .img.gz) cannot be streamed from disk; decompress it first", header->dataFile.string());
    }
    auto index = niftiVolumeIndex(*header, volumeIndex);
    if (!index) return R::failureFrom(index);
    auto volumeType = niftiVolumeType(*header);
    if (!volumeType) return R::failure(volumeType.errorText(), where);
    const auto sample = niftiSampleType(header->datatype);
    if (!sample) return R::failure("unsupported NIfTI datatype " + std::to_string(header->datatype), where);
    // The orientation exactly as readVolume gives it (io/NiftiFile: sform, qform or method 1 → LPS).
    auto orientation = niftiOrientation(*header);
    if (!orientation) return R::failureFrom(orientation);
    RawVolumeLayout layout;
    layout.headerFile = path;
    layout.dataFile = header->dataFile;
    layout.format = VolumeFormat::Nifti;
    layout.dims = header->dims3();
    layout.sampleType = *sample;
    layout.volumeType = *volumeType;
    layout.bigEndian = header->swapped != (std::endian::native == std::endian::big);
    layout.scaled = header->scaled();
    layout.slope = header->sclSlope;
    layout.intercept = header->sclInter;
    layout.dataOffset = niftiVolumeOffset(*header, *index);
    layout.geometry = orientation->geometry;
    layout.warnings = orientation->warnings;
    layout.orientationSource = orientation->source;
    layout.volumeCount = header->volumeCount();
    layout.volumeIndex = *index;
    if (auto ok = checkDataSize(layout); !ok) return R::failure(ok.errorText(), where);
    return layout;
}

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

Result<RawVolumeLayout> readNrrdGeometry(const fs::path& path, int volumeIndex) {
    auto fields = readNrrdFields(path);
    if (!fields) return R::failureFrom(fields);
    return nrrdHeaderLayout(path, *fields, volumeIndex);
}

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
