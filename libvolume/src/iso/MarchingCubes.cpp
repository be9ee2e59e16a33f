// Reference marching cubes (Lorensen & Cline 1987; course notes 8.3.2).
//
// The volume is cut into slabs of cubes between slices k and k+1; threads take contiguous runs of
// slabs (a oneTBB task each). Within a run, vertices are made once per cut grid edge (x and y
// edges of each slice plane, z edges of each slab) and shared by every cube around that edge. Runs meet at shared slice
// planes; those vertices are identified by their global edge number and welded when the runs are
// concatenated, so every thread count gives the same surface (same triangles, vertex order aside).
#include "isolab/volume/MarchingCubes.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <unordered_map>

#include "iso/CaseTable.h"
#include "iso/LevelCheck.h"
#include "iso/GridVertex.h"
#include "isolab/geom/Parallel.h"

namespace isolab::volume {
namespace {

using geom::TriangleMesh;

struct Chunk {
    int64_t k0 = 0, k1 = 0;  // slabs [k0, k1): cubes between slices k and k+1
    std::vector<std::array<float, 3>> positions, normals;
    std::vector<std::array<uint32_t, 3>> triangles;
    // Vertices on the chunk's first and last slice planes, by global edge id, for welding.
    std::vector<std::pair<uint64_t, uint32_t>> firstPlane, lastPlane;
    std::string error;
};

template <class T>
class Extractor {
public:
    Extractor(const Volume& volume, const T* data, const IsoOptions& options)
        : m_volume(volume), m_data(data), m_level(options.level), m_normals(options.normals),
          m_nx(volume.dims()[0]), m_ny(volume.dims()[1]), m_nz(volume.dims()[2]),
          m_table(detail::caseTable(detail::FaceRule::JoinInside)), m_bounds{{0, 0, 0}, {m_nx - 1, m_ny - 1, m_nz - 1}} {
        m_jacobianInverseT.resize(static_cast<std::size_t>(m_nz));
        for (int64_t k = 0; k < m_nz; ++k)
            m_jacobianInverseT[static_cast<std::size_t>(k)] = volume.geometry.jacobian(k, m_nz).inverse().transposed();
    }

    /// Extracts the chunk's slabs in order; afterSlab() runs after each.
    template <class AfterSlab>
    void run(Chunk& chunk, const std::atomic<bool>& cancel, AfterSlab&& afterSlab) {
        const int64_t nx = m_nx, ny = m_ny;
        const auto planeSize = static_cast<std::size_t>(nx * ny);
        // Vertex ids: x edges and y edges of the lower and upper plane, z edges of the slab.
        std::vector<int32_t> xLow(planeSize, -1), yLow(planeSize, -1), xHigh(planeSize, -1), yHigh(planeSize, -1), zSlab(planeSize, -1);
        makePlaneVertices(chunk, chunk.k0, xLow, yLow, &chunk.firstPlane);
        for (int64_t k = chunk.k0; k < chunk.k1; ++k) {
            if (cancel.load(std::memory_order_relaxed)) return;
            makePlaneVertices(chunk, k + 1, xHigh, yHigh, k + 1 == chunk.k1 ? &chunk.lastPlane : nullptr);
            makeSlabVertices(chunk, k, zSlab);
            for (int64_t j = 0; j + 1 < ny; ++j) {
                for (int64_t i = 0; i + 1 < nx; ++i) {
                    int mask = 0;
                    for (int c = 0; c < 8; ++c) {
                        const int64_t ci = i + (c & 1), cj = j + ((c >> 1) & 1), ck = k + ((c >> 2) & 1);
                        mask |= inside(m_data[m_volume.index(ci, cj, ck)]) ? (1 << c) : 0;
                    }
                    const detail::CaseEntry& entry = m_table[static_cast<std::size_t>(mask)];
                    if (entry.triangleCount == 0) continue;
                    const std::size_t p = static_cast<std::size_t>(i + nx * j);
                    const std::array<int32_t, 12> ids{
                        xLow[p], xLow[p + static_cast<std::size_t>(nx)], xHigh[p], xHigh[p + static_cast<std::size_t>(nx)],
                        yLow[p], yLow[p + 1], yHigh[p], yHigh[p + 1],
                        zSlab[p], zSlab[p + 1], zSlab[p + static_cast<std::size_t>(nx)], zSlab[p + static_cast<std::size_t>(nx) + 1]};
                    for (int t = 0; t < entry.triangleCount; ++t) {
                        const auto& tri = entry.triangles[static_cast<std::size_t>(t)];
                        const int32_t a = ids[static_cast<std::size_t>(tri[0])], b = ids[static_cast<std::size_t>(tri[1])],
                                      c = ids[static_cast<std::size_t>(tri[2])];
                        ISOLAB_CHECK(a >= 0 && b >= 0 && c >= 0);
                        chunk.triangles.push_back({uint32_t(a), uint32_t(b), uint32_t(c)});
                    }
                }
            }
            std::swap(xLow, xHigh);
            std::swap(yLow, yHigh);
            afterSlab();
        }
    }

private:
    bool inside(T v) const { return static_cast<double>(v) >= m_level; }  // NaN is outside

    uint64_t edgeId(int axis, int64_t i, int64_t j, int64_t k) const {
        return (static_cast<uint64_t>(m_volume.index(i, j, k)) * 3u) + static_cast<uint64_t>(axis);
    }

    /// Gradient at a grid point in patient space (central differences, one-sided at the border).
    Vec3d gradient(int64_t i, int64_t j, int64_t k) const {
        auto at = [&](int64_t a, int64_t b, int64_t c) { return static_cast<double>(m_data[m_volume.index(a, b, c)]); };
        return detail::gridGradient(at, m_bounds, m_jacobianInverseT[static_cast<std::size_t>(k)], i, j, k);
    }

    uint32_t addVertex(Chunk& chunk, int64_t i, int64_t j, int64_t k, int axis) {
        int64_t i2 = i, j2 = j, k2 = k;
        (axis == 0 ? i2 : axis == 1 ? j2 : k2) += 1;
        const double va = static_cast<double>(m_data[m_volume.index(i, j, k)]);
        const double vb = static_cast<double>(m_data[m_volume.index(i2, j2, k2)]);
        const double t = detail::edgeParameter(m_level, va, vb);
        const Vec3d pa = m_volume.geometry.patientFromVoxel(double(i), double(j), double(k));
        const Vec3d pb = m_volume.geometry.patientFromVoxel(double(i2), double(j2), double(k2));
        const Vec3d p = pa + (pb - pa) * t;
        chunk.positions.push_back({float(p.x), float(p.y), float(p.z)});
        if (m_normals) {
            const Vec3d n = detail::edgeNormal(gradient(i, j, k), gradient(i2, j2, k2), t);
            chunk.normals.push_back({float(n.x), float(n.y), float(n.z)});
        }
        return static_cast<uint32_t>(chunk.positions.size() - 1);
    }

    void makePlaneVertices(Chunk& chunk, int64_t k, std::vector<int32_t>& xIds, std::vector<int32_t>& yIds,
                           std::vector<std::pair<uint64_t, uint32_t>>* seam) {
        std::fill(xIds.begin(), xIds.end(), -1);
        std::fill(yIds.begin(), yIds.end(), -1);
        for (int64_t j = 0; j < m_ny; ++j) {
            for (int64_t i = 0; i < m_nx; ++i) {
                const bool here = inside(m_data[m_volume.index(i, j, k)]);
                const std::size_t p = static_cast<std::size_t>(i + m_nx * j);
                if (i + 1 < m_nx && here != inside(m_data[m_volume.index(i + 1, j, k)])) {
                    const uint32_t id = addVertex(chunk, i, j, k, 0);
                    xIds[p] = static_cast<int32_t>(id);
                    if (seam) seam->push_back({edgeId(0, i, j, k), id});
                }
                if (j + 1 < m_ny && here != inside(m_data[m_volume.index(i, j + 1, k)])) {
                    const uint32_t id = addVertex(chunk, i, j, k, 1);
                    yIds[p] = static_cast<int32_t>(id);
                    if (seam) seam->push_back({edgeId(1, i, j, k), id});
                }
            }
        }
    }

    void makeSlabVertices(Chunk& chunk, int64_t k, std::vector<int32_t>& zIds) {
        std::fill(zIds.begin(), zIds.end(), -1);
        for (int64_t j = 0; j < m_ny; ++j)
            for (int64_t i = 0; i < m_nx; ++i)
                if (inside(m_data[m_volume.index(i, j, k)]) != inside(m_data[m_volume.index(i, j, k + 1)]))
                    zIds[static_cast<std::size_t>(i + m_nx * j)] = static_cast<int32_t>(addVertex(chunk, i, j, k, 2));
    }

    const Volume& m_volume;
    const T* m_data;
    double m_level;
    bool m_normals;
    int64_t m_nx, m_ny, m_nz;
    const std::array<detail::CaseEntry, 256>& m_table;
    detail::SampleBounds m_bounds;
    std::vector<Mat3d> m_jacobianInverseT;
};

}  // namespace

Result<TriangleMesh> marchingCubes(const Volume& volume, const IsoOptions& options) {
    using R = Result<TriangleMesh>;
    if (auto reason = detail::invalidIsoInputReason(volume, options.level)) return R::failure(*reason);
    if (auto reason = detail::emptySurfaceReason(volume, options.level)) return R::failure(*reason);
    if (auto reason = detail::degenerateSliceReason(volume)) return R::failure(*reason);
    const auto& dims = volume.dims();

    // One chunk of contiguous slabs per worker the `threads` option gives: the chunks, and so the
    // vertex order, depend on that number only, never on which thread runs what (oneTBB tasks).
    const int64_t slabs = dims[2] - 1;
    const int threads = static_cast<int>(std::min<int64_t>(geom::workerCount(options.threads), slabs));
    std::vector<Chunk> chunks(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) {
        chunks[static_cast<std::size_t>(t)].k0 = slabs * t / threads;
        chunks[static_cast<std::size_t>(t)].k1 = slabs * (t + 1) / threads;
    }
    std::atomic<int64_t> slabsDone{0};
    std::atomic<bool> cancel{false};
    // Progress after every slab, but only from the calling thread (a chunk is a long task).
    const std::thread::id caller = std::this_thread::get_id();
    auto afterSlab = [&] {
        const int64_t done = slabsDone.fetch_add(1, std::memory_order_relaxed) + 1;
        if (options.progress && std::this_thread::get_id() == caller && !options.progress(double(done) / double(slabs))) cancel = true;
    };

    volume.visit([&](const auto* data) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
        Extractor<T> extractor(volume, data, options);
        geom::ParallelOptions parallel;
        parallel.threads = threads;
        geom::parallelFor(threads, [&](int64_t t0, int64_t t1) {
            for (int64_t t = t0; t < t1; ++t) extractor.run(chunks[static_cast<std::size_t>(t)], cancel, afterSlab);
            return !cancel.load();
        }, parallel);
    });
    if (options.progress && !cancel && !options.progress(1.0)) cancel = true;
    if (cancel) return R::failure("cancelled");

    // Concatenate the chunks, welding each seam plane onto the previous chunk's last plane.
    uint64_t vertexTotal = 0, triangleTotal = 0;
    for (const auto& c : chunks) {
        vertexTotal += c.positions.size();
        triangleTotal += c.triangles.size();
    }
    if (auto ok = options.budget.check(vertexTotal * (options.normals ? 24u : 12u) + triangleTotal * 12u, 1, "the isosurface mesh"); !ok)
        return R::failureFrom(ok);
    if (vertexTotal >= std::numeric_limits<uint32_t>::max())
        return R::failure("the isosurface has more than 4 billion vertices");

    TriangleMesh mesh;
    mesh.positions.reserve(vertexTotal);
    if (options.normals) mesh.normals.reserve(vertexTotal);
    mesh.triangles.reserve(triangleTotal);
    std::unordered_map<uint64_t, uint32_t> previousLastPlane;
    for (auto& c : chunks) {
        std::vector<uint32_t> remap(c.positions.size(), std::numeric_limits<uint32_t>::max());
        for (const auto& [edge, local] : c.firstPlane) {
            auto it = previousLastPlane.find(edge);
            if (it != previousLastPlane.end()) remap[local] = it->second;
        }
        for (std::size_t v = 0; v < c.positions.size(); ++v) {
            if (remap[v] != std::numeric_limits<uint32_t>::max()) continue;
            remap[v] = static_cast<uint32_t>(mesh.positions.size());
            mesh.positions.push_back(c.positions[v]);
            if (options.normals) mesh.normals.push_back(c.normals[v]);
        }
        for (const auto& t : c.triangles) mesh.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
        previousLastPlane.clear();
        for (const auto& [edge, local] : c.lastPlane) previousLastPlane.emplace(edge, remap[local]);
        c = Chunk{};  // release memory early
    }
    return mesh;
}

}  // namespace isolab::volume
