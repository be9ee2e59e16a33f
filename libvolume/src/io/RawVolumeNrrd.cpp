// Raw volume layouts: NRRD headers (teem's format description, https://teem.sourceforge.net/nrrd/format.html); also readVolume's NRRD geometry.
#include "io/ItkImageIO.h"
#include "io/RawVolumeHeaders.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace isolab::volume::detail {
namespace fs = std::filesystem;

namespace {

using R = Result<RawVolumeLayout>;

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

}  // namespace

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

Result<RawVolumeLayout> readNrrdGeometry(const fs::path& path, int volumeIndex) {
    auto fields = readNrrdFields(path);
    if (!fields) return R::failureFrom(fields);
    return nrrdHeaderLayout(path, *fields, volumeIndex);
}

}  // namespace isolab::volume::detail
