// The isosurface in pieces (IsoPieces.h): piece i is the slab of cube layers [c0, c1) of
// pieceExtent, run through the MC33 engine on slices c0..c1 with the ghost slices c0 - 1 and c1 + 1
// as gradient samples (iso/FlyingEdges33.h, the entry point StreamedIso.cpp uses) and the whole
// volume's geometry, so every position and normal is the in-memory one bit for bit. The engine
// lists the vertices of the slab's first and last slice by grid edge; those on a slice shared with
// a neighbour piece get the global edge id as their key. mergePieces concatenates the pieces in
// index order and welds each shared vertex onto the one its lower neighbour made, as StreamedIso
// welds its slabs, so the merged mesh is extractIsosurface's with its vertices in the same order
// as the streamed one's.
#include "isolab/volume/IsoPieces.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <unordered_map>

#include "iso/FlyingEdges33.h"
#include "iso/LevelCheck.h"

namespace isolab::volume {
namespace fs = std::filesystem;
using geom::TriangleMesh;

namespace {

std::string levelOutsideMessage(double level, double lo, double hi) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "level %g is outside the data range [%g, %g]: the surface would be empty", level, lo, hi);
    return buffer;
}

/// FNV-1a over raw bytes.
void mix(uint64_t& hash, const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t b = 0; b < bytes; ++b) {
        hash ^= p[b];
        hash *= 1099511628211ull;
    }
}

/// Checks shared by both sources: the method, the level, the grid, the piece's extent.
Result<PieceExtent> checkedExtent(const Dims& dims, const IsoOptions& options, int64_t index, int64_t count) {
    using R = Result<PieceExtent>;
    if (options.method != IsoMethod::MC33)
        return R::failure("pieces are extracted with MC33 (--method mc33): the reference marching cubes is not split into pieces");
    if (!std::isfinite(options.level)) return R::failure("level is not a finite number");
    if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2) return R::failure("the volume needs at least 2 samples along each axis for an isosurface");
    return pieceExtent(dims, index, count);
}

/// The piece from its slab (slices c0..c1 of the whole volume, in memory), the ghost slices (or
/// null at the volume's ends) and the whole volume's geometry.
Result<IsoPiece> pieceFromSlab(const Volume& slab, const void* below, const void* above, const VolumeGeometry& whole, const Dims& dims,
                               const IsoOptions& options, int64_t index, int64_t count, const PieceExtent& extent) {
    using R = Result<IsoPiece>;
    IsoPiece piece;
    PieceInfo& info = piece.info;
    info.index = index;
    info.count = count;
    info.dims = dims;
    info.extent = extent;
    info.level = options.level;
    info.method = options.method;
    info.normals = options.normals;
    info.range = slab.range();
    info.geometryHash = geometryFingerprint(whole);
    if (options.statistics) *options.statistics = IsoStatistics{};
    // A slab wholly on one side of the level has no cut edge, not even on its shared slices.
    if (std::isnan(info.range[0]) || options.level < info.range[0] || options.level > info.range[1]) return piece;
    detail::Mc33Slab seams;
    if (options.normals) {
        seams.below = below;
        seams.above = above;
    }
    seams.whole = &whole;
    seams.firstSlice = extent.firstLayer;
    seams.wholeSlices = dims[2];
    auto mesh = detail::mc33Slab(slab, options, seams);
    if (!mesh) return R::failureFrom(mesh);
    piece.mesh = std::move(*mesh);
    info.vertices = piece.mesh.positions.size();
    info.triangles = piece.mesh.triangles.size();
    piece.keys.assign(piece.mesh.positions.size(), kUnsharedVertex);
    const uint64_t sliceEdges = 3u * static_cast<uint64_t>(dims[0]) * static_cast<uint64_t>(dims[1]);
    // Slab-local edge ids (slice 0 of the slab is slice c0) to global ones.
    const uint64_t offset = sliceEdges * static_cast<uint64_t>(extent.firstLayer);
    if (extent.firstLayer > 0)
        for (const auto& [edge, v] : seams.firstPlane) piece.keys[v] = edge + offset;
    if (extent.endLayer < dims[2] - 1)
        for (const auto& [edge, v] : seams.lastPlane) piece.keys[v] = edge + offset;
    return piece;
}

}  // namespace

Result<PieceExtent> pieceExtent(const Dims& dims, int64_t index, int64_t count) {
    using R = Result<PieceExtent>;
    if (count < 1) return R::failure("the piece count must be at least 1, not " + std::to_string(count));
    if (index < 0 || index >= count)
        return R::failure("piece " + std::to_string(index) + " of " + std::to_string(count) + " does not exist (pieces are numbered 0 to " +
                          std::to_string(count - 1) + ")");
    if (dims[2] < 2) return R::failure("the volume needs at least 2 slices to be split into pieces");
    const int64_t layers = dims[2] - 1;
    if (layers >= (int64_t(1) << 32)) return R::failure("a volume of more than 2^32 slices cannot be split into pieces");
    if (count > layers)
        return R::failure(std::to_string(count) + " pieces of a volume of " + std::to_string(dims[2]) + " slices: there are only " +
                          std::to_string(layers) + " cube layers to share out (at most " + std::to_string(layers) + " pieces)");
    // layers·i/n without overflow (i <= count <= layers < 2^32).
    auto boundary = [&](int64_t i) { return static_cast<int64_t>(static_cast<uint64_t>(layers) * static_cast<uint64_t>(i) / static_cast<uint64_t>(count)); };
    return PieceExtent{boundary(index), boundary(index + 1)};
}

Result<std::pair<int64_t, int64_t>> parsePieceSpec(std::string_view text) {
    using R = Result<std::pair<int64_t, int64_t>>;
    std::string quoted = "'";  // appended, not "'" + ...: GCC 12's -Wrestrict misfires on that
    quoted.append(text).append("'");
    const auto slash = text.find('/');
    auto number = [](std::string_view s, int64_t& out) {
        if (s.empty() || s.size() > 12 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; })) return false;
        return std::from_chars(s.data(), s.data() + s.size(), out).ec == std::errc{};
    };
    int64_t index = 0, count = 0;
    if (slash == std::string_view::npos || !number(text.substr(0, slash), index) || !number(text.substr(slash + 1), count))
        return R::failure("piece " + quoted + " is not I/N (piece I of N, I from 0, e.g. 0/4)");
    if (count < 1) return R::failure("piece " + quoted + ": N must be at least 1");
    if (index >= count) return R::failure("piece " + quoted + ": I must be below N (pieces are numbered 0 to " + std::to_string(count - 1) + ")");
    return std::pair{index, count};
}

uint64_t geometryFingerprint(const VolumeGeometry& g) {
    uint64_t hash = 14695981039346656037ull;
    mix(hash, g.spacingMm.data(), sizeof g.spacingMm);
    const double origin[3] = {g.originMm.x, g.originMm.y, g.originMm.z};
    mix(hash, origin, sizeof origin);
    for (int c = 0; c < 3; ++c) {
        const Vec3d column = g.direction.column(c);
        const double d[3] = {column.x, column.y, column.z};
        mix(hash, d, sizeof d);
    }
    for (const auto& p : g.slicePositionsMm) {
        const double d[3] = {p.x, p.y, p.z};
        mix(hash, d, sizeof d);
    }
    return hash;
}

Result<IsoPiece> extractPiece(const Volume& volume, const IsoOptions& options, int64_t index, int64_t count) {
    using R = Result<IsoPiece>;
    if (volume.empty()) return R::failure("no volume to extract from");
    if (auto extent = checkedExtent(volume.dims(), options, index, count); !extent) return R::failureFrom(extent);
    if (auto reason = detail::degenerateSliceReason(volume)) return R::failure(*reason);
    return extractPiece(volume, 0, volume.geometry, volume.dims(), options, index, count);
}

Result<IsoPiece> extractPiece(const Volume& slices, int64_t firstSlice, const VolumeGeometry& whole, const Dims& dims,
                              const IsoOptions& options, int64_t index, int64_t count) {
    using R = Result<IsoPiece>;
    if (slices.empty()) return R::failure("no volume to extract from");
    const Dims held = slices.dims();
    if (held[0] != dims[0] || held[1] != dims[1])
        return R::failure("the slices held have " + std::to_string(held[0]) + "x" + std::to_string(held[1]) + " samples, the volume " +
                          std::to_string(dims[0]) + "x" + std::to_string(dims[1]));
    return extractPiece(slices.data(), slices.scalarType(), firstSlice, held[2], whole, dims, options, index, count);
}

Result<IsoPiece> extractPiece(const void* slices, ScalarType type, int64_t firstSlice, int64_t sliceCount, const VolumeGeometry& whole,
                              const Dims& dims, const IsoOptions& options, int64_t index, int64_t count) {
    using R = Result<IsoPiece>;
    if (!slices || sliceCount < 1) return R::failure("no volume to extract from");
    auto extent = checkedExtent(dims, options, index, count);
    if (!extent) return R::failureFrom(extent);
    const int64_t c0 = extent->firstLayer, c1 = extent->endLayer;
    const int64_t need0 = std::max<int64_t>(c0 - 1, 0), need1 = std::min<int64_t>(c1 + 1, dims[2] - 1);
    if (firstSlice < 0 || firstSlice > need0 || firstSlice + sliceCount - 1 < need1)
        return R::failure("piece " + std::to_string(index) + " of " + std::to_string(count) + " needs slices " + std::to_string(need0) + ".." +
                          std::to_string(need1) + " of " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                          ", but holds slices " + std::to_string(firstSlice) + ".." + std::to_string(firstSlice + sliceCount - 1));
    if (!whole.isAffine() && static_cast<int64_t>(whole.slicePositionsMm.size()) != dims[2])
        return R::failure("the geometry has " + std::to_string(whole.slicePositionsMm.size()) + " slice positions for " + std::to_string(dims[2]) + " slices");
    for (int64_t k = c0; k <= c1; ++k)
        if (std::abs(whole.jacobian(k, dims[2]).determinant()) < 1e-12)
            return R::failure("the voxel geometry is degenerate at slice " + std::to_string(k));
    const std::size_t sliceBytes = static_cast<std::size_t>(dims[0] * dims[1]) * bytesPerVoxel(type);
    auto slab = Volume::allocate({dims[0], dims[1], c1 - c0 + 1}, type, options.budget);
    if (!slab) return R::failureFrom(slab);
    // Slice k of the whole volume is slice k - firstSlice of the slices held.
    const auto* bytes = static_cast<const std::byte*>(slices);
    auto slice = [&](int64_t k) { return bytes + sliceBytes * static_cast<std::size_t>(k - firstSlice); };
    std::memcpy(slab->data(), slice(c0), slab->sizeBytes());
    slab->geometry = whole;
    if (!whole.isAffine()) {
        const auto& all = whole.slicePositionsMm;
        slab->geometry.slicePositionsMm.assign(all.begin() + c0, all.begin() + c1 + 1);
    }
    slab->geometry.originMm = whole.slicePosition(c0, dims[2]);
    const void* below = c0 > 0 ? slice(c0 - 1) : nullptr;
    const void* above = c1 + 1 < dims[2] ? slice(c1 + 1) : nullptr;
    return pieceFromSlab(*slab, below, above, whole, dims, options, index, count, *extent);
}

Result<IsoPiece> extractPiece(const RawVolumeLayout& layout, const IsoOptions& options, int64_t index, int64_t count) {
    using R = Result<IsoPiece>;
    const std::string where = layout.headerFile.string();
    const Dims dims = layout.dims;
    auto extent = checkedExtent(dims, options, index, count);
    if (!extent) return R::failure(extent.errorText(), where);
    if (!layout.geometry.isAffine()) return R::failure("a raw file's pieces need an affine grid (no per-slice positions)", where);
    if (std::abs(layout.geometry.jacobian(0, dims[2]).determinant()) < 1e-12) return R::failure("the voxel geometry is degenerate at slice 0", where);
    const int64_t c0 = extent->firstLayer, c1 = extent->endLayer;
    auto slab = readRawSlab(layout, c0, c1 - c0 + 1, options.budget);
    if (!slab) return R::failureFrom(slab);
    std::vector<unsigned char> fileBuffer;
    std::vector<std::byte> below, above;
    if (options.normals && c0 > 0) {
        below.resize(static_cast<std::size_t>(layout.sliceMemoryBytes()));
        if (auto ok = readRawSlices(layout, c0 - 1, 1, below.data(), fileBuffer); !ok) return R::failureFrom(ok);
    }
    if (options.normals && c1 + 1 < dims[2]) {
        above.resize(static_cast<std::size_t>(layout.sliceMemoryBytes()));
        if (auto ok = readRawSlices(layout, c1 + 1, 1, above.data(), fileBuffer); !ok) return R::failureFrom(ok);
    }
    auto piece = pieceFromSlab(*slab, below.empty() ? nullptr : below.data(), above.empty() ? nullptr : above.data(), layout.geometry, dims, options,
                               index, count, *extent);
    if (!piece) return R::failure(piece.errorText(), where);
    return piece;
}

Result<IsoPiece> extractPiece(const fs::path& path, const ReadOptions& read, const IsoOptions& options, int64_t index, int64_t count) {
    using R = Result<IsoPiece>;
    if (auto layout = readRawVolumeLayout(path, read.volumeIndex)) return extractPiece(*layout, options, index, count);
    auto loaded = readVolume(path, read);
    if (!loaded) return R::failureFrom(loaded);
    if (!loaded->volume.report.placedInPatientSpace)
        return R::failure(path.string() + ": a 2-D image not placed in patient space (no ImagePositionPatient/ImageOrientationPatient) has no isosurface");
    auto piece = extractPiece(loaded->volume, options, index, count);
    if (!piece) return R::failure(path.string() + ": " + piece.errorText());
    return piece;
}

namespace {

/// Merges the pieces whose headers (info and source; the meshes may be empty) are @p pieces, sorted
/// by index: the set is checked first, then load(i) gives piece i's mesh and keys, one at a time
/// (a piece from memory or read from its file), and each is welded onto the one below and released.
Result<TriangleMesh> mergeSorted(const std::vector<IsoPiece>& pieces, const std::function<Result<IsoPiece>(std::size_t)>& load) {
    using R = Result<TriangleMesh>;
    if (pieces.empty()) return R::failure("no pieces to merge");
    const PieceInfo& first = pieces.front().info;
    const int64_t count = first.count;
    std::vector<std::string> sources(static_cast<std::size_t>(std::max<int64_t>(count, 1)));
    for (const auto& p : pieces)
        if (p.info.index >= 0 && p.info.index < count) sources[static_cast<std::size_t>(p.info.index)] = p.source;
    auto named = [&sources](const PieceInfo& p) {
        const bool known = p.index >= 0 && p.index < static_cast<int64_t>(sources.size()) && !sources[static_cast<std::size_t>(p.index)].empty();
        return "piece " + std::to_string(p.index) + "/" + std::to_string(p.count) + (known ? " (" + sources[static_cast<std::size_t>(p.index)] + ")" : "");
    };
    for (const auto& p : pieces) {
        const PieceInfo& info = p.info;
        const std::string who = named(info);
        if (info.count != count) return R::failure(who + " is from a split into " + std::to_string(info.count) + " pieces, " + named(first) + " from one into " + std::to_string(count));
        if (info.dims != first.dims) return R::failure(who + " and " + named(first) + " are from volumes of different dims");
        if (info.geometryHash != first.geometryHash) return R::failure(who + " and " + named(first) + " are from volumes of different geometry");
        if (info.level != first.level) return R::failure(who + " and " + named(first) + " are at different levels (" + std::to_string(info.level) + ", " + std::to_string(first.level) + ")");
        if (info.method != first.method) return R::failure(who + " and " + named(first) + " were extracted with different methods");
        if (info.normals != first.normals) return R::failure(who + " has " + (info.normals ? "" : "no ") + "normals, " + named(first) + (first.normals ? " has" : " has none"));
        auto extent = pieceExtent(info.dims, info.index, info.count);
        if (!extent || *extent != info.extent) return R::failure(who + " does not hold the cube layers of piece " + std::to_string(info.index) + " of " + std::to_string(count));
    }
    for (std::size_t i = 1; i < pieces.size(); ++i)
        if (pieces[i].info.index == pieces[i - 1].info.index)
            return R::failure("piece " + std::to_string(pieces[i].info.index) + "/" + std::to_string(count) + " is given twice" +
                              (pieces[i - 1].source.empty() ? std::string() : " (" + pieces[i - 1].source + " and " + pieces[i].source + ")"));
    if (static_cast<int64_t>(pieces.size()) != count) {
        std::string missing;
        int listed = 0;
        std::size_t at = 0;
        for (int64_t i = 0; i < count && listed < 8; ++i) {
            if (at < pieces.size() && pieces[at].info.index == i) {
                ++at;
                continue;
            }
            missing += (listed++ ? ", " : "") + std::to_string(i);
        }
        return R::failure(std::to_string(count - static_cast<int64_t>(pieces.size())) + " of the " + std::to_string(count) +
                          " pieces are missing (piece " + missing + (count - static_cast<int64_t>(pieces.size()) > listed ? ", ..." : "") + ")");
    }

    // The level against the whole range, as extractIsosurface checks it.
    double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo;
    for (const auto& p : pieces) {
        if (std::isnan(p.info.range[0])) continue;
        lo = std::isnan(lo) ? p.info.range[0] : std::min(lo, p.info.range[0]);
        hi = std::isnan(hi) ? p.info.range[1] : std::max(hi, p.info.range[1]);
    }
    if (std::isnan(lo)) return R::failure("every voxel is NaN: there is no surface to extract");
    if (first.level < lo || first.level > hi) return R::failure(levelOutsideMessage(first.level, lo, hi));

    uint64_t vertexTotal = 0, triangleTotal = 0;
    for (const auto& p : pieces) {
        vertexTotal += p.info.vertices;
        triangleTotal += p.info.triangles;
    }
    if (vertexTotal >= std::numeric_limits<uint32_t>::max()) return R::failure("the merged isosurface has more than 4 billion vertices");
    TriangleMesh mesh;
    mesh.positions.reserve(vertexTotal);
    if (first.normals) mesh.normals.reserve(vertexTotal);
    mesh.triangles.reserve(triangleTotal);
    const uint64_t sliceEdges = 3u * static_cast<uint64_t>(first.dims[0]) * static_cast<uint64_t>(first.dims[1]);
    // The vertices of the slice shared with the next piece, by key: each must be met again there.
    std::unordered_map<uint64_t, uint32_t> previousTop;
    for (std::size_t n = 0; n < pieces.size(); ++n) {
        const PieceInfo& info = pieces[n].info;
        auto loaded = load(n);
        if (!loaded) return R::failureFrom(loaded);
        IsoPiece& p = *loaded;
        if (p.info.index != info.index || p.info.extent != info.extent || p.info.geometryHash != info.geometryHash || p.info.normals != info.normals ||
            p.mesh.positions.size() != info.vertices || p.mesh.triangles.size() != info.triangles)
            return R::failure(named(info) + " changed while it was merged");
        if (p.keys.size() != p.mesh.positions.size() || (info.normals && p.mesh.normals.size() != p.mesh.positions.size()))
            return R::failure(named(info) + " has a key and a normal for some vertices only");
        std::vector<uint32_t> remap(p.mesh.positions.size());
        std::unordered_map<uint64_t, uint32_t> top;
        for (std::size_t v = 0; v < p.mesh.positions.size(); ++v) {
            const uint64_t key = p.keys[v];
            const bool onBottom = key != kUnsharedVertex && static_cast<int64_t>(key / sliceEdges) == info.extent.firstLayer && info.extent.firstLayer > 0;
            if (onBottom) {
                const auto it = previousTop.find(key);
                if (it == previousTop.end())
                    return R::failure(named(info) + " does not meet piece " + std::to_string(info.index - 1) + ": a vertex of their shared slice " +
                                      std::to_string(info.extent.firstLayer) + " is only in piece " + std::to_string(info.index) +
                                      " (pieces of different data?)");
                remap[v] = it->second;
                previousTop.erase(it);
                continue;
            }
            remap[v] = static_cast<uint32_t>(mesh.positions.size());
            mesh.positions.push_back(p.mesh.positions[v]);
            if (first.normals) mesh.normals.push_back(p.mesh.normals[v]);
            if (key != kUnsharedVertex && !top.emplace(key, remap[v]).second)
                return R::failure(named(info) + ": two vertices on the same grid edge (key " + std::to_string(key) + ")");
        }
        if (!previousTop.empty())
            return R::failure(named(info) + " does not meet piece " + std::to_string(info.index - 1) + ": a vertex of their shared slice " +
                              std::to_string(info.extent.firstLayer) + " is only in piece " + std::to_string(info.index - 1) +
                              " (pieces of different data?)");
        for (const auto& t : p.mesh.triangles) mesh.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
        previousTop = std::move(top);
    }
    return mesh;
}

}  // namespace

Result<TriangleMesh> mergePieces(std::vector<IsoPiece> pieces) {
    for (auto& p : pieces) {
        p.info.vertices = p.mesh.positions.size();
        p.info.triangles = p.mesh.triangles.size();
    }
    std::sort(pieces.begin(), pieces.end(), [](const IsoPiece& a, const IsoPiece& b) { return a.info.index < b.info.index; });
    std::vector<IsoPiece> headers(pieces.size());
    for (std::size_t n = 0; n < pieces.size(); ++n) {
        headers[n].info = pieces[n].info;
        headers[n].source = pieces[n].source;
    }
    return mergeSorted(headers, [&pieces](std::size_t n) -> Result<IsoPiece> { return std::move(pieces[n]); });
}

Result<TriangleMesh> mergePieceFiles(const std::vector<fs::path>& paths) {
    using R = Result<TriangleMesh>;
    auto files = pieceFilesOf(paths);
    if (!files) return R::failureFrom(files);
    // Headers first (the set is checked before anything big is read), then one piece at a time.
    std::vector<IsoPiece> headers;
    headers.reserve(files->size());
    for (const auto& f : *files) {
        auto header = readPieceHeader(f);
        if (!header) return R::failureFrom(header);
        headers.push_back(std::move(*header));
    }
    std::stable_sort(headers.begin(), headers.end(), [](const IsoPiece& a, const IsoPiece& b) { return a.info.index < b.info.index; });
    return mergeSorted(headers, [&headers](std::size_t n) { return readPieceFile(headers[n].source); });
}

}  // namespace isolab::volume
