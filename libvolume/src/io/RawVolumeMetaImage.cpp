// Raw volume layouts: MetaImage headers (ITK's metaio: .mha with the voxels, .mhd beside a data file).
#include "io/RawVolumeHeaders.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>

namespace isolab::volume::detail {
namespace fs = std::filesystem;

namespace {

using R = Result<RawVolumeLayout>;

std::optional<RawSampleType> metaType(const std::string& name) {
    static const std::map<std::string, RawSampleType> types{{"MET_UCHAR", RawSampleType::UInt8},  {"MET_SHORT", RawSampleType::Int16},
                                                            {"MET_USHORT", RawSampleType::UInt16}, {"MET_INT", RawSampleType::Int32},
                                                            {"MET_FLOAT", RawSampleType::Float32}, {"MET_DOUBLE", RawSampleType::Float64}};
    const auto it = types.find(name);
    if (it == types.end()) return std::nullopt;
    return it->second;
}

}  // namespace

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

}  // namespace isolab::volume::detail
