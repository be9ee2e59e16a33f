// Out-of-core isosurfaces: slabs of slices streamed from disk through the engine that
// IsoOptions::method names, welded at the shared slices by global edge id (the scheme
// MarchingCubes.cpp uses between its thread chunks).
//
// Slab s covers cube layers [c0, c1) and holds slices c0..c1; the next slab starts at slice c1, so
// every cube is extracted exactly once and with the same eight samples as in memory. Both engines
// decide a cell from its own samples only (MC33's face decisions use the face's four values, its
// interior vertices stay inside the cell), so the only vertices two slabs share are those of the
// grid edges on their common slice.
//
// MC33 (the default) runs on the slab in the patient frame with the halo slices c0 - 1 and c1 + 1
// as gradient samples (iso/FlyingEdges33.h), and lists its seam vertices by edge: its normals are
// the in-memory ones as they come. The reference marchingCubes sees only the slab: each slab is
// extracted in a local frame (origin at its first slice), so a vertex's grid edge is recovered
// from its position without large-coordinate rounding, and the vertices whose gradient reads a
// slab's first or last slice get the in-memory normal recomputed from the halos with the shared
// formula of iso/GridVertex.h. StreamedIsoTest compares both with the in-core result.
#include "isolab/volume/StreamedIso.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "iso/FlyingEdges33.h"
#include "iso/GridVertex.h"
#include "isolab/geom/Parallel.h"

namespace isolab::volume {
namespace fs = std::filesystem;
using geom::TriangleMesh;

namespace detail {
namespace {

/// Working memory of marchingCubes per slice voxel and thread (five int32 edge-id planes); the
/// MC33 engine needs less (bitsets and about 50 bytes per row).
constexpr uint64_t kEngineBytesPerSliceVoxel = 5 * sizeof(int32_t);
/// A vertex is on a grid edge when two of its voxel coordinates are this close to integers
/// (float positions in the slab frame are good to ~1e-4 voxel for 4096-voxel axes; edge
/// parameters are at least kCornerGuard from the corners).
constexpr double kOnGridTolerance = 4e-4;

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

uint64_t meshBytes(uint64_t vertices, uint64_t triangles, bool normals) {
    return vertices * (normals ? 24u : 12u) + triangles * 12u;
}

/// One slab's share of the output, kept until the final mesh is assembled.
struct Block {
    std::vector<std::array<float, 3>> positions, normals;
    std::vector<std::array<uint32_t, 3>> triangles;
    uint64_t bytes() const {
        return positions.size() * sizeof(positions[0]) + normals.size() * sizeof(normals[0]) + triangles.size() * sizeof(triangles[0]);
    }
};

/// The grid edge a vertex lies on, in slab-local voxel coordinates.
struct EdgeOf {
    bool onEdge = false;
    int axis = 0;
    int64_t i = 0, j = 0, k = 0;  // lower end of the edge
};

EdgeOf edgeOf(const Vec3d& q) {
    EdgeOf e;
    std::array<double, 3> distance{};
    for (int a = 0; a < 3; ++a) distance[static_cast<std::size_t>(a)] = std::abs(q[a] - std::round(q[a]));
    const auto axis = static_cast<int>(std::max_element(distance.begin(), distance.end()) - distance.begin());
    for (int a = 0; a < 3; ++a)
        if (a != axis && distance[static_cast<std::size_t>(a)] > kOnGridTolerance) return e;  // inside a cube (not a grid edge)
    e.onEdge = true;
    e.axis = axis;
    std::array<int64_t, 3> base{};
    for (int a = 0; a < 3; ++a)
        base[static_cast<std::size_t>(a)] = static_cast<int64_t>(a == axis ? std::floor(q[a]) : std::round(q[a]));
    e.i = base[0];
    e.j = base[1];
    e.k = base[2];
    return e;
}

/// Samples of slices c0 - 1 .. c1 + 1 of the whole volume (halos where they exist), by global k.
template <class T>
struct SlabSamples {
    const T* slab = nullptr;       // slices c0..c1
    const T* below = nullptr;      // slice c0 - 1 or null
    const T* above = nullptr;      // slice c1 + 1 or null
    int64_t nx = 0, ny = 0, nz = 0, c0 = 0, c1 = 0;

    double at(int64_t i, int64_t j, int64_t k) const {
        const int64_t p = i + nx * j;
        if (k < c0) return static_cast<double>(below[p]);
        if (k > c1) return static_cast<double>(above[p]);
        return static_cast<double>(slab[p + nx * ny * (k - c0)]);
    }
};

/// The in-memory normal of the vertex on edge (axis, i, j, k) (global k), with the formula both
/// engines use (iso/GridVertex.h).
template <class T>
std::array<float, 3> seamNormal(const SlabSamples<T>& s, const Mat3d& jacobianInverseT, double level, int axis, int64_t i, int64_t j, int64_t k) {
    auto at = [&s](int64_t a, int64_t b, int64_t c) { return s.at(a, b, c); };
    const SampleBounds bounds{{0, 0, 0}, {s.nx - 1, s.ny - 1, s.nz - 1}};
    int64_t i2 = i, j2 = j, k2 = k;
    (axis == 0 ? i2 : axis == 1 ? j2 : k2) += 1;
    const double t = edgeParameter(level, s.at(i, j, k), s.at(i2, j2, k2));
    const Vec3d n = edgeNormal(gridGradient(at, bounds, jacobianInverseT, i, j, k), gridGradient(at, bounds, jacobianInverseT, i2, j2, k2), t);
    return {float(n.x), float(n.y), float(n.z)};
}

std::string levelOutsideMessage(double level, double lo, double hi) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "level %g is outside the data range [%g, %g]: the surface would be empty", level, lo, hi);
    return buffer;
}

}  // namespace
}  // namespace detail

Result<StreamingPlan> planStreaming(const RawVolumeLayout& layout, const IsoOptions& options, const StreamingOptions& streamingOptions) {
    using R = Result<StreamingPlan>;
    const std::string where = layout.headerFile.string();
    if (layout.dims[0] < 2 || layout.dims[1] < 2 || layout.dims[2] < 2)
        return R::failure("the volume needs at least 2 samples along each axis for an isosurface", where);
    const int threads = geom::workerCount(options.threads);
    StreamingPlan plan;
    const uint64_t slice = layout.sliceMemoryBytes();
    plan.volumeBytes = layout.volumeMemoryBytes();
    const uint64_t halos = 2 * slice;
    const uint64_t conversion = layout.needsConversion() ? layout.sliceFileBytes() : 0;
    const uint64_t engine = detail::kEngineBytesPerSliceVoxel * layout.sliceVoxels() * static_cast<uint64_t>(threads);
    plan.fixedBytes = halos + conversion + engine;
    plan.minimumBytes = 2 * slice + plan.fixedBytes;
    const uint64_t budget = options.budget.limit();
    const char* which = options.budget.bytes != 0 ? " memory budget (--max-memory)" : " of available memory";
    const std::string sliceText = std::to_string(layout.dims[0]) + "x" + std::to_string(layout.dims[1]) + " " + scalarTypeName(layout.volumeType);
    if (budget < plan.minimumBytes)
        return R::failure("streaming needs at least " + formatBytes(plan.minimumBytes) + " (a slab of two " + sliceText +
                              " slices, two halo slices and the extraction's working memory) before any output, over the " + formatBytes(budget) + which,
                          where);
    const int64_t layers = layout.dims[2] - 1;
    if (streamingOptions.slabLayers > 0) {
        plan.slabLayers = std::min(streamingOptions.slabLayers, layers);
        const uint64_t need = static_cast<uint64_t>(plan.slabLayers + 1) * slice + plan.fixedBytes;
        if (need > budget)
            return R::failure("slabs of " + std::to_string(plan.slabLayers + 1) + " " + sliceText + " slices need " + formatBytes(need) + ", over the " +
                                  formatBytes(budget) + which,
                              where);
    } else {
        // A quarter of the budget for the slab; the rest for the engine, the slab's mesh and the output.
        const uint64_t share = std::max(budget / 4, plan.minimumBytes);
        const uint64_t slices = (share - plan.fixedBytes) / slice;
        plan.slabLayers = std::clamp<int64_t>(static_cast<int64_t>(std::min<uint64_t>(slices, uint64_t(1) << 40)) - 1, 1, layers);
    }
    plan.slabBytes = static_cast<uint64_t>(plan.slabLayers + 1) * slice;
    plan.slabCount = (layers + plan.slabLayers - 1) / plan.slabLayers;
    return plan;
}

Result<bool> needsStreaming(const fs::path& path, const MemoryBudget& budget, int threads) {
    auto layout = readRawVolumeLayout(path);
    if (!layout) return Result<bool>::failureFrom(layout);
    return needsStreaming(*layout, budget, threads);
}

bool needsStreaming(const RawVolumeLayout& layout, const MemoryBudget& budget, int threads) {
    const uint64_t engine = detail::kEngineBytesPerSliceVoxel * layout.sliceVoxels() * static_cast<uint64_t>(geom::workerCount(threads));
    return layout.volumeMemoryBytes() + engine > budget.limit();
}

Result<TriangleMesh> streamedIsosurface(const fs::path& path, const IsoOptions& options, const StreamingOptions& streamingOptions, StreamingReport* report) {
    auto layout = readRawVolumeLayout(path);
    if (!layout) return Result<TriangleMesh>::failureFrom(layout);
    return streamedIsosurface(*layout, options, streamingOptions, report);
}

Result<TriangleMesh> streamedIsosurface(const RawVolumeLayout& layout, const IsoOptions& options, const StreamingOptions& streamingOptions,
                                        StreamingReport* report) {
    using R = Result<TriangleMesh>;
    using Clock = detail::Clock;
    const std::string where = layout.headerFile.string();
    if (!std::isfinite(options.level)) return R::failure("level is not a finite number");
    if (!layout.geometry.isAffine()) return R::failure("streaming needs an affine grid (no per-slice positions)", where);
    const Mat3d jacobian = layout.geometry.jacobian(0, layout.dims[2]);
    if (std::abs(jacobian.determinant()) < 1e-12) return R::failure("the voxel geometry is degenerate at slice 0", where);
    auto planned = planStreaming(layout, options, streamingOptions);
    if (!planned) return R::failureFrom(planned);
    const StreamingPlan plan = *planned;
    StreamingReport local;
    StreamingReport& rep = report ? *report : local;
    rep = StreamingReport{};
    rep.plan = plan;
    if (options.statistics) *options.statistics = IsoStatistics{};

    const int64_t nx = layout.dims[0], ny = layout.dims[1], nz = layout.dims[2];
    const uint64_t budget = options.budget.limit();
    const char* which = options.budget.bytes != 0 ? " memory budget (--max-memory)" : " of available memory";
    const uint64_t slice = layout.sliceMemoryBytes();
    const Mat3d jacobianInverseT = jacobian.inverse().transposed();
    // The slab frame: the volume's axes, origin at the slab's first slice.
    VolumeGeometry slabGeometry = layout.geometry;
    slabGeometry.originMm = Vec3d{0, 0, 0};
    auto edgeId = [&](int axis, int64_t i, int64_t j, int64_t k) {
        return static_cast<uint64_t>(i + nx * (j + ny * k)) * 3u + static_cast<uint64_t>(axis);
    };

    std::vector<detail::Block> blocks;
    uint64_t blocksBytes = 0, vertexTotal = 0, triangleTotal = 0;
    std::unordered_map<uint64_t, uint32_t> previousLastPlane;  // edge id → global vertex index
    std::vector<unsigned char> fileBuffer;
    std::vector<std::byte> below(static_cast<std::size_t>(slice)), above(static_cast<std::size_t>(slice));
    double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo;
    const int64_t layers = nz - 1;

    for (int64_t c0 = 0; c0 < layers; c0 += plan.slabLayers) {
        const int64_t c1 = std::min(c0 + plan.slabLayers, layers);
        const int64_t sliceCount = c1 - c0 + 1;
        const uint64_t slabBytes = static_cast<uint64_t>(sliceCount) * slice;
        const uint64_t held = blocksBytes + slabBytes + plan.fixedBytes;
        rep.peakAccountedBytes = std::max(rep.peakAccountedBytes, held);
        if (held > budget)
            return R::failure("the isosurface mesh needs more than " + formatBytes(blocksBytes) + " by slice " + std::to_string(c0) + " of " +
                                  std::to_string(nz) + "; with the slab being read that is over the " + formatBytes(budget) + which,
                              where);

        const auto readStart = Clock::now();
        auto slab = Volume::allocate({nx, ny, sliceCount}, layout.volumeType, MemoryBudget{budget});
        if (!slab) return R::failure(slab.errorText(), where);
        if (auto ok = readRawSlices(layout, c0, sliceCount, slab->data(), fileBuffer); !ok) return R::failureFrom(ok);
        const bool haloBelow = c0 > 0, haloAbove = c1 < nz - 1;
        if (options.normals && haloBelow)
            if (auto ok = readRawSlices(layout, c0 - 1, 1, below.data(), fileBuffer); !ok) return R::failureFrom(ok);
        if (options.normals && haloAbove)
            if (auto ok = readRawSlices(layout, c1 + 1, 1, above.data(), fileBuffer); !ok) return R::failureFrom(ok);
        rep.bytesRead += layout.sliceFileBytes() * static_cast<uint64_t>(sliceCount + (options.normals ? int(haloBelow) + int(haloAbove) : 0));
        rep.readSeconds += detail::secondsSince(readStart);
        slab->geometry = slabGeometry;

        const auto extractStart = Clock::now();
        const auto range = slab->range();
        if (!std::isnan(range[0])) {
            lo = std::isnan(lo) ? range[0] : std::min(lo, range[0]);
            hi = std::isnan(hi) ? range[1] : std::max(hi, range[1]);
        }
        // A slab wholly on one side of the level has no cut edge, not even on its seam slices.
        if (std::isnan(range[0]) || options.level < range[0] || options.level > range[1]) {
            previousLastPlane.clear();
            rep.extractSeconds += detail::secondsSince(extractStart);
            if (options.progress && !options.progress(double(c1) / double(layers))) return R::failure("cancelled");
            continue;
        }
        IsoOptions slabOptions = options;
        slabOptions.budget = MemoryBudget{budget - std::min(budget, held)};
        if (slabOptions.budget.bytes == 0) slabOptions.budget.bytes = 1;
        slabOptions.progress = nullptr;
        if (options.progress) {
            const double first = double(c0) / double(layers), span = double(c1 - c0) / double(layers);
            slabOptions.progress = [&options, first, span](double f) { return options.progress(first + span * f); };
        }
        const bool mc33 = options.method == IsoMethod::MC33;
        const Vec3d origin = layout.geometry.slicePosition(c0, nz);
        detail::Mc33Slab seams;
        IsoStatistics slabStatistics;
        if (mc33) {
            slab->geometry.originMm = origin;
            if (options.normals && haloBelow) seams.below = below.data();
            if (options.normals && haloAbove) seams.above = above.data();
            if (options.statistics) slabOptions.statistics = &slabStatistics;
        }
        auto part = mc33 ? detail::mc33Slab(*slab, slabOptions, seams) : marchingCubes(*slab, slabOptions);
        if (!part) {
            const std::string text = part.errorText();
            if (text == "cancelled") return R::failure("cancelled");
            return R::failure(text + " (in slices " + std::to_string(c0) + ".." + std::to_string(c1) + ")", where);
        }
        if (options.statistics) {
            options.statistics->ambiguousCells += slabStatistics.ambiguousCells;
            options.statistics->interiorTests += slabStatistics.interiorTests;
            options.statistics->tunnels += slabStatistics.tunnels;
            options.statistics->interiorVertices += slabStatistics.interiorVertices;
        }
        const bool withNormals = options.normals && part->hasNormals();
        const uint64_t sliceOffset = static_cast<uint64_t>(nx * ny * c0) * 3u;  // local edge id + this = global edge id
        for (auto& entry : seams.firstPlane) entry.first += sliceOffset;
        for (auto& entry : seams.lastPlane) entry.first += sliceOffset;
        if (!mc33) {
            // The reference mesh does not list its seam vertices: recover each vertex's grid edge from
            // its slab-frame position, give the vertices whose gradient reads the slab's first or last
            // slice the in-memory normal, and move positions to the patient frame.
            const Mat3d voxelFromSlab = Mat3d::fromColumns(layout.geometry.direction.column(0) * layout.geometry.spacingMm[0],
                                                           layout.geometry.direction.column(1) * layout.geometry.spacingMm[1],
                                                           layout.geometry.direction.column(2) * layout.geometry.spacingMm[2])
                                            .inverse();
            const int64_t lastLocal = c1 - c0;
            slab->visit([&](const auto* data) {
                using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
                detail::SlabSamples<T> samples{data, reinterpret_cast<const T*>(below.data()), reinterpret_cast<const T*>(above.data()), nx, ny, nz, c0, c1};
                for (std::size_t v = 0; v < part->positions.size(); ++v) {
                    auto& p = part->positions[v];
                    const Vec3d inSlab{p[0], p[1], p[2]};
                    const detail::EdgeOf e = detail::edgeOf(voxelFromSlab * inSlab);
                    const bool onFirst = e.onEdge && e.axis != 2 && e.k == 0;
                    const bool onLast = e.onEdge && e.axis != 2 && e.k == lastLocal;
                    if (onFirst) seams.firstPlane.push_back({edgeId(e.axis, e.i, e.j, c0), static_cast<uint32_t>(v)});
                    if (onLast) seams.lastPlane.push_back({edgeId(e.axis, e.i, e.j, c1), static_cast<uint32_t>(v)});
                    if (withNormals) {
                        const bool bottomLayer = e.onEdge && e.axis == 2 && e.k == 0, topLayer = e.onEdge && e.axis == 2 && e.k == lastLocal - 1;
                        if ((haloBelow && (onFirst || bottomLayer)) || (haloAbove && (onLast || topLayer)))
                            part->normals[v] = detail::seamNormal(samples, jacobianInverseT, options.level, e.axis, e.i, e.j, e.k + c0);
                    }
                    const Vec3d patient = origin + inSlab;
                    p = {float(patient.x), float(patient.y), float(patient.z)};
                }
            });
        }
        const uint64_t seamBytes = (seams.firstPlane.size() + seams.lastPlane.size()) * sizeof(seams.firstPlane[0]);
        rep.peakAccountedBytes =
            std::max(rep.peakAccountedBytes, held + seamBytes + detail::meshBytes(part->positions.size(), part->triangles.size(), options.normals));

        // Weld onto the previous slab's last slice.
        constexpr uint32_t kUnset = std::numeric_limits<uint32_t>::max();
        std::vector<uint32_t> remap(part->positions.size(), kUnset);
        for (const auto& [edge, v] : seams.firstPlane)
            if (const auto it = previousLastPlane.find(edge); it != previousLastPlane.end()) remap[v] = it->second;
        detail::Block block;
        for (std::size_t v = 0; v < part->positions.size(); ++v) {
            if (remap[v] != kUnset) continue;
            remap[v] = static_cast<uint32_t>(vertexTotal + block.positions.size());
            block.positions.push_back(part->positions[v]);
            if (withNormals) block.normals.push_back(part->normals[v]);
        }
        std::unordered_map<uint64_t, uint32_t> lastPlane;
        lastPlane.reserve(seams.lastPlane.size());
        for (const auto& [edge, v] : seams.lastPlane) lastPlane.emplace(edge, remap[v]);
        block.triangles.reserve(part->triangles.size());
        for (const auto& t : part->triangles) block.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
        part = TriangleMesh{};
        vertexTotal += block.positions.size();
        triangleTotal += block.triangles.size();
        if (vertexTotal >= std::numeric_limits<uint32_t>::max()) return R::failure("the isosurface has more than 4 billion vertices", where);
        block.positions.shrink_to_fit();
        block.normals.shrink_to_fit();
        blocksBytes += block.bytes();
        blocks.push_back(std::move(block));
        previousLastPlane = std::move(lastPlane);
        rep.extractSeconds += detail::secondsSince(extractStart);
    }
    if (std::isnan(lo)) return R::failure("every voxel is NaN: there is no surface to extract", where);
    if (options.level < lo || options.level > hi) return R::failure(detail::levelOutsideMessage(options.level, lo, hi), where);
    if (options.progress && !options.progress(1.0)) return R::failure("cancelled");

    // The final mesh is written block by block and each block freed once copied, so at most the
    // mesh and the largest block are resident together.
    const auto assembleStart = Clock::now();
    uint64_t largest = 0;
    for (const auto& b : blocks) largest = std::max(largest, b.bytes());
    const uint64_t total = detail::meshBytes(vertexTotal, triangleTotal, options.normals);
    rep.peakAccountedBytes = std::max(rep.peakAccountedBytes, total + largest);
    if (total + largest > budget)
        return R::failure("the isosurface mesh (" + std::to_string(triangleTotal) + " triangles) needs " + formatBytes(total + largest) +
                              " to assemble, over the " + formatBytes(budget) + which,
                          where);
    TriangleMesh mesh;
    mesh.positions.reserve(vertexTotal);
    if (options.normals) mesh.normals.reserve(vertexTotal);
    mesh.triangles.reserve(triangleTotal);
    for (auto& b : blocks) {
        mesh.positions.insert(mesh.positions.end(), b.positions.begin(), b.positions.end());
        mesh.normals.insert(mesh.normals.end(), b.normals.begin(), b.normals.end());
        mesh.triangles.insert(mesh.triangles.end(), b.triangles.begin(), b.triangles.end());
        b = detail::Block{};
    }
    rep.assembleSeconds = detail::secondsSince(assembleStart);
    return mesh;
}

}  // namespace isolab::volume
