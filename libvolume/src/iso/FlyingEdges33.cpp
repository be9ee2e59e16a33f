// The production isosurface engine: Marching Cubes 33 topology (iso/Mc33Topology.h) in the
// edge-based passes of Flying Edges (Schroeder, Maynard & Geveci 2015, "Flying edges: a
// high-performance scalable isocontouring algorithm").
//
// A row is the line of samples (·, j, k). Each row owns the grid edges that start on it: its x
// edges and the y and z edges towards rows (j+1, k) and (j, k+1). The passes:
//  1. classify: each row's inside flags as a bitset; its cut x edges counted and the row trimmed
//     to [first cut, last cut] (Flying Edges' computational trimming), with the classes of its
//     first and last sample, which tell when the trimmed-away parts of four rows still differ;
//  2. count: per row, cut y and z edges, and for the row of cells (·, j, k) the MC33
//     configuration of every non-empty cell: triangles and interior vertices;
//  3. prefix sums give every row its first vertex and triangle; the mesh is allocated once;
//  4. generate: each row writes its vertices (x, then y, then z edges, then interior vertices of
//     its cells) and its cells' triangles, finding edge vertices with running counters along the
//     four rows around the cells.
// Rows are spread over threads by slices (a TBB task a slice); every id is a prefix sum, so the
// mesh is the same for every thread count. Memory besides the mesh: about 50 bytes per row.
//
// Bitsets of 64 samples replace Flying Edges' per-edge case bytes: a word of cells is skipped at
// once when none of its edges is cut, and no per-voxel array is kept between passes.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "iso/LevelCheck.h"
#include "iso/CaseTable.h"
#include "iso/FlyingEdges33.h"
#include "iso/GridVertex.h"
#include "iso/Mc33Cell.h"
#include "iso/Mc33Topology.h"
#include "isolab/geom/Parallel.h"
#include "isolab/volume/MarchingCubes.h"

namespace isolab::volume {
namespace {

using geom::TriangleMesh;

std::size_t u(int64_t i) { return static_cast<std::size_t>(i); }

struct RowTrim {
    int32_t first = 0;  ///< first cut x edge, nx if none
    int32_t last = 0;   ///< last cut x edge + 1, 0 if none
    bool leftInside = false, rightInside = false;
};

struct RowCounts {
    uint32_t x = 0, y = 0, z = 0, extra = 0, triangles = 0;
};

/// Cut edges (bit e for edge e) of each corner mask.
const std::array<uint16_t, 256>& cutEdges() {
    static const std::array<uint16_t, 256> table = [] {
        std::array<uint16_t, 256> t{};
        for (int m = 0; m < 256; ++m)
            for (int e = 0; e < 12; ++e) {
                const auto& ec = detail::kEdgeCorners[u(e)];
                if (((m >> ec[0]) & 1) != ((m >> ec[1]) & 1)) t[u(m)] = static_cast<uint16_t>(t[u(m)] | (1u << e));
            }
        return t;
    }();
    return table;
}

/// Runs work(k) for every work unit k in [0, count) (a slice or a tile of rows; geom::parallelFor, oneTBB), with
/// progress in [from, to] reported from the calling thread; false when cancelled.
template <class Work>
bool forEachSlice(int threads, int64_t count, Work&& work, const IsoOptions& options, double from, double to) {
    geom::ParallelOptions parallel;
    parallel.threads = threads;
    if (options.progress) parallel.progress = [&](double f) { return options.progress(from + (to - from) * f); };
    return geom::parallelFor(count, [&](int64_t k0, int64_t k1) {
        for (int64_t k = k0; k < k1; ++k) work(k);
        return true;
    }, parallel);
}

/// Sizes an output array to n elements, asking Linux for transparent huge pages first (the
/// system's "madvise" mode): the zero-filling resize then takes a page fault per 2 MiB instead
/// of per 4 KiB, a large part of the time left when the mesh is written once.
template <class V>
void resizeOutput(V& v, uint64_t n) {
    v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const std::size_t bytes = v.capacity() * sizeof(typename V::value_type);
    if (bytes >= (std::size_t(4) << 20)) {
        const auto page = static_cast<uintptr_t>(sysconf(_SC_PAGESIZE));
        const auto begin = (reinterpret_cast<uintptr_t>(v.data()) + page - 1) / page * page;
        const auto end = (reinterpret_cast<uintptr_t>(v.data()) + bytes) / page * page;
        if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
    }
#endif
    v.resize(n);
}

template <class T>
class FlyingEdges33 {
public:
    /// seams: a slab's halo slices and seam lists (iso/FlyingEdges33.h), or null in memory.
    FlyingEdges33(const Volume& volume, const T* data, const IsoOptions& options, detail::Mc33Slab* seams)
        : m_volume(volume), m_data(data), m_level(options.level), m_normals(options.normals), m_nx(volume.dims()[0]),
          m_ny(volume.dims()[1]), m_nz(volume.dims()[2]), m_words((m_nx + 63) / 64), m_table(detail::mc33Table()), m_seams(seams) {
        // Gradients read slices through m_slices[k + 1], so a slab's halos are slices -1 and nz.
        const T* below = seams ? static_cast<const T*>(seams->below) : nullptr;
        const T* above = seams ? static_cast<const T*>(seams->above) : nullptr;
        m_slices.resize(u(m_nz + 2));
        m_slices[0] = below;
        for (int64_t k = 0; k < m_nz; ++k) m_slices[u(k + 1)] = data + m_nx * m_ny * k;
        m_slices[u(m_nz + 1)] = above;
        m_bounds = {{0, 0, below ? -1 : 0}, {m_nx - 1, m_ny - 1, above ? m_nz : m_nz - 1}};
        if constexpr (std::is_integral_v<T>) {
            // v >= level  <=>  v >= ceil(level) for integers.
            const double c = std::ceil(m_level);
            m_threshold = static_cast<int64_t>(std::clamp(c, -9.0e18, 9.0e18));
        }
        const bool whole = seams && seams->whole;
        const auto& g = whole ? *seams->whole : volume.geometry;
        const int64_t first = whole ? seams->firstSlice : 0, slices = whole ? seams->wholeSlices : m_nz;
        m_slicePositions.resize(u(m_nz));
        m_jacobianInverseT.resize(u(m_nz));
        for (int64_t k = 0; k < m_nz; ++k) {
            m_slicePositions[u(k)] = g.patientFromVoxel(0, 0, double(first + k));
            m_jacobianInverseT[u(k)] = g.jacobian(first + k, slices).inverse().transposed();
        }
        m_rowStep = g.direction.column(0) * g.spacingMm[0];
        m_columnStep = g.direction.column(1) * g.spacingMm[1];
        const auto rows = u(m_ny * m_nz);
        m_trims.resize(rows);
        m_counts.resize(rows);
        // Pass 1's inside flags, kept for passes 2 and 4 (a bit a voxel), so the voxels are read
        // once; without room for them the later passes classify the rows again.
        if (options.budget.check(uint64_t(rows) * uint64_t(m_words), 8, "the isosurface's inside flags")) m_bits.resize(rows * u(m_words));
    }

    // --- pass 1 ---
    void classifySlice(int64_t k) {
        std::vector<uint64_t> scratch(m_bits.empty() ? u(m_words) : 0);
        for (int64_t j = 0; j < m_ny; ++j) {
            uint64_t* bits = m_bits.empty() ? scratch.data() : &m_bits[u(rowIndex(j, k) * m_words)];
            makeBits(j, k, bits);
            RowTrim& trim = m_trims[u(rowIndex(j, k))];
            trim.first = static_cast<int32_t>(m_nx);
            trim.last = 0;
            uint32_t cuts = 0;
            for (int64_t w = 0; w < m_words; ++w) {
                const uint64_t x = xCuts(bits, w);
                if (!x) continue;
                if (trim.first == m_nx) trim.first = static_cast<int32_t>(64 * w + std::countr_zero(x));
                trim.last = static_cast<int32_t>(64 * w + 63 - std::countl_zero(x) + 1);
                cuts += static_cast<uint32_t>(std::popcount(x));
            }
            trim.leftInside = bits[0] & 1u;
            trim.rightInside = (bits[u((m_nx - 1) / 64)] >> ((m_nx - 1) % 64)) & 1u;
            m_counts[u(rowIndex(j, k))].x = cuts;
        }
    }

    // --- passes 2 and 4 share the walk over rows ---
    /// Work units of passes 2 and 4: tiles of rows when pass 1's bitsets are kept (every row is
    /// then independent), else slices (rolling bitsets). A slab with seam lists walks by slices
    /// too, so that one thread appends a seam slice's vertices in order.
    bool tiled() const { return !m_bits.empty() && !m_seams; }
    int64_t workUnits() const { return tiled() ? tilesY() * ((m_nz + kTileSlices - 1) / kTileSlices) : m_nz; }

    template <bool Generate>
    void walk(int64_t unit, IsoStatistics& stats) {
        if (!tiled()) return walkSlice<Generate>(unit, stats);
        // A tile of kTileRows × kTileSlices rows: the gradients' neighbouring rows and slices are
        // read while still in cache, instead of once per slice walk (a slice's surface samples
        // outgrow the L2 cache).
        const int64_t j0 = (unit % tilesY()) * kTileRows, k0 = (unit / tilesY()) * kTileSlices;
        const int64_t j1 = std::min(j0 + kTileRows, m_ny), k1 = std::min(k0 + kTileSlices, m_nz);
        detail::Mc33Polygons scratch;
        detail::Mc33Counters counters;
        for (int64_t k = k0; k < k1; ++k) {
            const bool hasUpper = k + 1 < m_nz;
            for (int64_t j = j0; j < j1; ++j) {
                const bool hasNext = j + 1 < m_ny;
                rowWork<Generate>(j, k, storedBits(j, k), hasNext ? storedBits(j + 1, k) : nullptr, hasUpper ? storedBits(j, k + 1) : nullptr,
                                  hasNext && hasUpper ? storedBits(j + 1, k + 1) : nullptr, scratch, counters, stats);
            }
        }
        addCounters<Generate>(counters, stats);
    }

    template <bool Generate>
    void walkSlice(int64_t k, IsoStatistics& stats) {
        const bool hasUpper = k + 1 < m_nz;
        const auto W = u(m_words);
        // Rows j and j+1 of slices k and k+1: pass 1's bitsets, or (when the budget refused
        // them) rolling ones made again from the voxels.
        const bool stored = !m_bits.empty();
        std::vector<uint64_t> storage(stored ? 0 : 4 * W, 0);
        uint64_t* low[2] = {storage.data(), storage.data() + (stored ? 0 : W)};
        uint64_t* high[2] = {storage.data() + (stored ? 0 : 2 * W), storage.data() + (stored ? 0 : 3 * W)};
        if (!stored) {
            makeBits(0, k, low[0]);
            if (hasUpper) makeBits(0, k + 1, high[0]);
        }
        detail::Mc33Polygons scratch;
        detail::Mc33Counters counters;
        for (int64_t j = 0; j < m_ny; ++j) {
            const bool hasNext = j + 1 < m_ny;
            const uint64_t *b00, *b10, *b01, *b11;
            if (stored) {
                b00 = storedBits(j, k), b10 = hasNext ? storedBits(j + 1, k) : nullptr;
                b01 = hasUpper ? storedBits(j, k + 1) : nullptr, b11 = hasNext && hasUpper ? storedBits(j + 1, k + 1) : nullptr;
            } else {
                b00 = low[j & 1], b10 = low[(j + 1) & 1], b01 = high[j & 1], b11 = high[(j + 1) & 1];
                if (hasNext) {
                    makeBits(j + 1, k, low[(j + 1) & 1]);
                    if (hasUpper) makeBits(j + 1, k + 1, high[(j + 1) & 1]);
                }
            }
            rowWork<Generate>(j, k, b00, b10, b01, b11, scratch, counters, stats);
        }
        addCounters<Generate>(counters, stats);
    }

    /// Prefix sums; returns false when the mesh would not fit 32-bit indices.
    bool prefixSums(uint64_t& vertices, uint64_t& triangles) {
        m_vertexBase.resize(m_counts.size());
        m_triangleBase.resize(m_counts.size());
        vertices = triangles = 0;
        for (std::size_t r = 0; r < m_counts.size(); ++r) {
            const RowCounts& c = m_counts[r];
            m_vertexBase[r] = vertices;
            m_triangleBase[r] = triangles;
            vertices += uint64_t(c.x) + c.y + c.z + c.extra;
            triangles += c.triangles;
        }
        return vertices < std::numeric_limits<uint32_t>::max();
    }

    void setOutput(TriangleMesh* mesh) { m_mesh = mesh; }

private:
    static constexpr int64_t kTileRows = 16, kTileSlices = 16;
    int64_t tilesY() const { return (m_ny + kTileRows - 1) / kTileRows; }

    /// Row (j, k)'s part of pass 2 (its y and z edge counts, its cells' triangles) or pass 4 (its
    /// vertices and its cells' triangles); b10, b01, b11 are ignored past the grid.
    template <bool Generate>
    void rowWork(int64_t j, int64_t k, const uint64_t* b00, const uint64_t* b10, const uint64_t* b01, const uint64_t* b11,
                 detail::Mc33Polygons& scratch, detail::Mc33Counters& counters, IsoStatistics& stats) {
        const bool hasNext = j + 1 < m_ny, hasUpper = k + 1 < m_nz;
        if constexpr (Generate) {
            emitRowVertices(j, k, b00, hasNext ? b10 : nullptr, hasUpper ? b01 : nullptr);
        } else {
            RowCounts& c = m_counts[u(rowIndex(j, k))];
            c.y = hasNext ? countDifferences(b00, b10) : 0;
            c.z = hasUpper ? countDifferences(b00, b01) : 0;
        }
        if (hasNext && hasUpper) cellRow<Generate>(j, k, b00, b10, b01, b11, scratch, counters, stats);
    }

    template <bool Generate>
    static void addCounters(const detail::Mc33Counters& counters, IsoStatistics& stats) {
        if constexpr (Generate) {
            stats.interiorTests += counters.interiorTests;
            stats.tunnels += counters.tunnels;
        }
    }

    int64_t rowIndex(int64_t j, int64_t k) const { return j + m_ny * k; }
    const uint64_t* storedBits(int64_t j, int64_t k) const { return &m_bits[u(rowIndex(j, k) * m_words)]; }
    const T* row(int64_t j, int64_t k) const { return m_data + m_nx * (j + m_ny * k); }

    bool inside(T v) const {
        if constexpr (std::is_integral_v<T>) return static_cast<int64_t>(v) >= m_threshold;
        else return static_cast<double>(v) >= m_level;  // NaN is outside
    }

    /// Inside flags of row (j, k), bit i of word i / 64; bits past the row are 0.
    void makeBits(int64_t j, int64_t k, uint64_t* bits) const {
        const T* values = row(j, k);
        int64_t i = 0;
#if defined(__SSE2__)
        if constexpr (std::is_same_v<T, int16_t>) {
            if (m_threshold > std::numeric_limits<int16_t>::min() && m_threshold <= std::numeric_limits<int16_t>::max()) {
                const __m128i below = _mm_set1_epi16(static_cast<int16_t>(m_threshold - 1));
                for (; i + 64 <= m_nx; i += 64) {
                    uint64_t word = 0;
                    for (int q = 0; q < 4; ++q) {
                        const T* p = values + i + 16 * q;
                        const __m128i a = _mm_cmpgt_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), below);
                        const __m128i b = _mm_cmpgt_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 8)), below);
                        word |= uint64_t(static_cast<uint32_t>(_mm_movemask_epi8(_mm_packs_epi16(a, b))) & 0xffffu) << (16 * q);
                    }
                    bits[u(i / 64)] = word;
                }
            }
        }
#endif
        for (; i < m_nx; i += 64) {
            uint64_t word = 0;
            const int64_t n = std::min<int64_t>(64, m_nx - i);
            for (int64_t b = 0; b < n; ++b) word |= uint64_t(inside(values[i + b])) << b;
            bits[u(i / 64)] = word;
        }
    }

    /// Cut x edges in word w: bit b set when samples 64w+b and 64w+b+1 differ (edges past the row masked).
    uint64_t xCuts(const uint64_t* bits, int64_t w) const {
        const uint64_t nextBits = w + 1 < m_words ? bits[u(w + 1)] : 0;
        return (bits[u(w)] ^ ((bits[u(w)] >> 1) | (nextBits << 63))) & edgeMask(w);
    }
    uint64_t edgeMask(int64_t w) const {
        const int64_t edges = m_nx - 1 - 64 * w;  // valid edges in this word
        return edges >= 64 ? ~uint64_t(0) : edges <= 0 ? 0 : (uint64_t(1) << edges) - 1;
    }
    uint32_t countDifferences(const uint64_t* a, const uint64_t* b) const {
        uint32_t n = 0;
        for (int64_t w = 0; w < m_words; ++w) n += static_cast<uint32_t>(std::popcount(a[u(w)] ^ b[u(w)]));
        return n;  // bits past the row are 0 in both
    }
    static int bit(const uint64_t* bits, int64_t i) { return static_cast<int>((bits[u(i >> 6)] >> (i & 63)) & 1u); }

    /// Cells [begin, end) of row (j, k) that may be cut: outside the four rows' trims every row is
    /// constant, and all four agree when their first (last) samples do (Flying Edges' trimming).
    std::pair<int64_t, int64_t> cellRange(int64_t j, int64_t k) const {
        const RowTrim* t[4] = {&m_trims[u(rowIndex(j, k))], &m_trims[u(rowIndex(j + 1, k))], &m_trims[u(rowIndex(j, k + 1))],
                               &m_trims[u(rowIndex(j + 1, k + 1))]};
        int64_t first = m_nx, last = 0;
        bool leftDiffer = false, rightDiffer = false;
        for (const RowTrim* r : t) {
            first = std::min<int64_t>(first, r->first);
            last = std::max<int64_t>(last, r->last);
            leftDiffer |= r->leftInside != t[0]->leftInside;
            rightDiffer |= r->rightInside != t[0]->rightInside;
        }
        return {leftDiffer ? 0 : first, rightDiffer ? m_nx - 1 : std::min(last, m_nx - 1)};
    }

    template <bool Generate>
    void cellRow(int64_t j, int64_t k, const uint64_t* b00, const uint64_t* b10, const uint64_t* b01, const uint64_t* b11,
                 detail::Mc33Polygons& scratch, detail::Mc33Counters& counters, IsoStatistics& stats) {
        const auto [begin, end] = cellRange(j, k);
        if (begin >= end) return;
        const T* rows[4] = {row(j, k), row(j + 1, k), row(j, k + 1), row(j + 1, k + 1)};
        const int64_t r00 = rowIndex(j, k), r10 = rowIndex(j + 1, k), r01 = rowIndex(j, k + 1), r11 = rowIndex(j + 1, k + 1);
        uint32_t triangles = 0, extras = 0;
        // Running vertex ids (generate pass): x edges of the four rows, y edges of rows (j,k) and
        // (j,k+1), z edges of rows (j,k) and (j+1,k); interior vertices after row (j,k)'s z edges.
        uint64_t cx[4]{}, cy[2]{}, cz[2]{}, extraId = 0, triangleId = 0;
        if constexpr (Generate) {
            const auto& c00 = m_counts[u(r00)];
            cx[0] = m_vertexBase[u(r00)], cx[1] = m_vertexBase[u(r10)], cx[2] = m_vertexBase[u(r01)], cx[3] = m_vertexBase[u(r11)];
            cy[0] = cx[0] + c00.x, cy[1] = cx[2] + m_counts[u(r01)].x;
            cz[0] = cy[0] + c00.y, cz[1] = cx[1] + m_counts[u(r10)].x + m_counts[u(r10)].y;
            extraId = cz[0] + c00.z;
            triangleId = m_triangleBase[u(r00)];
        }
        const auto& cuts = cutEdges();
        for (int64_t w = begin / 64; w <= (end - 1) / 64; ++w) {
            const uint64_t n00 = w + 1 < m_words ? b00[u(w + 1)] : 0, n10 = w + 1 < m_words ? b10[u(w + 1)] : 0;
            const uint64_t n01 = w + 1 < m_words ? b01[u(w + 1)] : 0, n11 = w + 1 < m_words ? b11[u(w + 1)] : 0;
            auto shifted = [](uint64_t a, uint64_t next) { return (a >> 1) | (next << 63); };
            const uint64_t p = (b00[u(w)] ^ b10[u(w)]) | (b01[u(w)] ^ b11[u(w)]) | (b00[u(w)] ^ b01[u(w)]) | (b10[u(w)] ^ b11[u(w)]);
            const uint64_t pNext = (n00 ^ n10) | (n01 ^ n11) | (n00 ^ n01) | (n10 ^ n11);
            uint64_t active = p | shifted(p, pNext) | (b00[u(w)] ^ shifted(b00[u(w)], n00)) | (b10[u(w)] ^ shifted(b10[u(w)], n10)) |
                              (b01[u(w)] ^ shifted(b01[u(w)], n01)) | (b11[u(w)] ^ shifted(b11[u(w)], n11));
            active &= edgeMask(w);
            // Restrict to [begin, end).
            if (w == begin / 64) active &= ~uint64_t(0) << (begin % 64);
            if (w == (end - 1) / 64 && (end % 64) != 0) active &= (uint64_t(1) << (end % 64)) - 1;
            while (active) {
                const int64_t i = 64 * w + std::countr_zero(active);
                active &= active - 1;
                const int mask = bit(b00, i) | bit(b00, i + 1) << 1 | bit(b10, i) << 2 | bit(b10, i + 1) << 3 | bit(b01, i) << 4 |
                                 bit(b01, i + 1) << 5 | bit(b11, i) << 6 | bit(b11, i + 1) << 7;
                bool ambiguous = false;
                const detail::Mc33Polygons* polygons = &detail::mc33CellPolygons(
                    m_table, mask, m_level, [&](int c) { return static_cast<double>(rows[c >> 1][i + (c & 1)]); }, scratch, counters, ambiguous);
                if constexpr (Generate) stats.ambiguousCells += ambiguous ? 1 : 0;
                if constexpr (!Generate) {
                    triangles += polygons->triangleCount;
                    extras += polygons->extraCount;
                } else {
                    const uint16_t cut = cuts[u(mask)];
                    auto has = [cut](int e) { return uint64_t((cut >> e) & 1u); };
                    std::array<uint32_t, 12 + detail::kMc33MaxExtras> ids;  // 0..11 and the extras set below
                    ids[0] = uint32_t(cx[0]), ids[1] = uint32_t(cx[1]), ids[2] = uint32_t(cx[2]), ids[3] = uint32_t(cx[3]);
                    ids[4] = uint32_t(cy[0]), ids[5] = uint32_t(cy[0] + has(4)), ids[6] = uint32_t(cy[1]), ids[7] = uint32_t(cy[1] + has(6));
                    ids[8] = uint32_t(cz[0]), ids[9] = uint32_t(cz[0] + has(8)), ids[10] = uint32_t(cz[1]), ids[11] = uint32_t(cz[1] + has(10));
                    cx[0] += has(0), cx[1] += has(1), cx[2] += has(2), cx[3] += has(3);
                    cy[0] += has(4), cy[1] += has(6), cz[0] += has(8), cz[1] += has(10);
                    for (int s = 0; s < polygons->extraCount; ++s) {
                        ids[u(12 + s)] = static_cast<uint32_t>(extraId);
                        emitExtraVertex(extraId++, i, j, k, polygons->extras[u(s)]);
                    }
                    stats.interiorVertices += polygons->extraCount;
                    for (int t = 0; t < polygons->triangleCount; ++t) {
                        const auto& tri = polygons->triangles[u(t)];
                        m_mesh->triangles[u(int64_t(triangleId++))] = {ids[u(tri[0])], ids[u(tri[1])], ids[u(tri[2])]};
                    }
                }
            }
        }
        if constexpr (!Generate) {
            m_counts[u(r00)].triangles = triangles;
            m_counts[u(r00)].extra = extras;
        }
    }

    // --- geometry ---
    Vec3d point(int64_t i, int64_t j, int64_t k) const {
        return m_slicePositions[u(k)] + m_rowStep * double(i) + m_columnStep * double(j);
    }

    /// Gradient at a grid point in patient space (central differences, one-sided at the border;
    /// a slab's halo slices count as inside the border), the formula the reference uses.
    Vec3d gradient(int64_t i, int64_t j, int64_t k) const {
        if (i > 0 && i + 1 < m_nx && j > 0 && j + 1 < m_ny && k > 0 && k + 1 < m_nz) {
            // Away from the bounds every difference is central and the slab's slices are
            // contiguous: gridGradient's arithmetic ((v+ - v-) / 2, then J^-T), without its clamps.
            const T* p = m_data + i + m_nx * (j + m_ny * k);
            const int64_t sz = m_nx * m_ny;
            auto central = [](T lo, T hi) { return (static_cast<double>(hi) - static_cast<double>(lo)) / 2.0; };
            return m_jacobianInverseT[u(k)] * Vec3d{central(p[-1], p[1]), central(p[-m_nx], p[m_nx]), central(p[-sz], p[sz])};
        }
        auto at = [&](int64_t a, int64_t b, int64_t c) { return static_cast<double>(m_slices[u(c + 1)][a + m_nx * b]); };
        return detail::gridGradient(at, m_bounds, m_jacobianInverseT[u(k)], i, j, k);
    }

    /// Vertex on the edge from grid point (i, j, k) along axis, with its outward normal.
    void edgeVertex(int64_t i, int64_t j, int64_t k, int axis, Vec3d& position, Vec3d& normal) const {
        const int64_t i2 = i + (axis == 0), j2 = j + (axis == 1), k2 = k + (axis == 2);
        const double va = static_cast<double>(m_data[i + m_nx * (j + m_ny * k)]);
        const double vb = static_cast<double>(m_data[i2 + m_nx * (j2 + m_ny * k2)]);
        const double t = detail::edgeParameter(m_level, va, vb);
        const Vec3d pa = point(i, j, k), pb = point(i2, j2, k2);
        position = pa + (pb - pa) * t;
        if (m_normals) normal = detail::edgeNormal(gradient(i, j, k), gradient(i2, j2, k2), t);
    }

    void store(uint64_t id, const Vec3d& p, const Vec3d& n) {
        m_mesh->positions[u(int64_t(id))] = {float(p.x), float(p.y), float(p.z)};
        if (m_normals) m_mesh->normals[u(int64_t(id))] = {float(n.x), float(n.y), float(n.z)};
    }

    void emitRowVertices(int64_t j, int64_t k, const uint64_t* b, const uint64_t* bNextRow, const uint64_t* bNextSlice) {
        const int64_t r = rowIndex(j, k);
        const RowCounts& c = m_counts[u(r)];
        uint64_t id = m_vertexBase[u(r)];
        Vec3d p, n;
        // A slab's seam slices list their x and y edge vertices; each slice is walked by one thread.
        std::vector<std::pair<uint64_t, uint32_t>>* seam = nullptr;
        if (m_seams) seam = k == 0 ? &m_seams->firstPlane : k == m_nz - 1 ? &m_seams->lastPlane : nullptr;
        auto emitBits = [&](uint64_t bits, int64_t w, int axis) {
            while (bits) {
                const int64_t i = 64 * w + std::countr_zero(bits);
                bits &= bits - 1;
                edgeVertex(i, j, k, axis, p, n);
                if (seam && axis != 2) seam->push_back({uint64_t(i + m_nx * (j + m_ny * k)) * 3u + uint64_t(axis), uint32_t(id)});
                store(id++, p, n);
            }
        };
        const RowTrim& trim = m_trims[u(r)];
        if (trim.first < trim.last)
            for (int64_t w = trim.first / 64; w <= (trim.last - 1) / 64; ++w) emitBits(xCuts(b, w), w, 0);
        ISOLAB_CHECK(id == m_vertexBase[u(r)] + c.x);
        if (bNextRow)
            for (int64_t w = 0; w < m_words; ++w) emitBits(b[u(w)] ^ bNextRow[u(w)], w, 1);
        if (bNextSlice)
            for (int64_t w = 0; w < m_words; ++w) emitBits(b[u(w)] ^ bNextSlice[u(w)], w, 2);
        ISOLAB_CHECK(id == m_vertexBase[u(r)] + c.x + c.y + c.z);
    }

    void emitExtraVertex(uint64_t id, int64_t i, int64_t j, int64_t k, const detail::Mc33Extra& extra) {
        Vec3d position, normal;
        detail::mc33ExtraVertex(
            extra,
            [&](int e, Vec3d& p, Vec3d& n) {
                const int corner = detail::kEdgeCorners[u(e)][0];
                edgeVertex(i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1), e / 4, p, n);
            },
            position, normal);
        store(id, position, normal);
    }

    const Volume& m_volume;
    const T* m_data;
    double m_level;
    bool m_normals;
    int64_t m_nx, m_ny, m_nz, m_words;
    int64_t m_threshold = 0;
    const detail::Mc33Table& m_table;
    detail::Mc33Slab* m_seams;
    std::vector<const T*> m_slices;
    detail::SampleBounds m_bounds;
    std::vector<Vec3d> m_slicePositions;
    std::vector<Mat3d> m_jacobianInverseT;
    Vec3d m_rowStep, m_columnStep;
    std::vector<uint64_t> m_bits;  ///< inside flags, m_words a row (rowIndex order), or empty
    std::vector<RowTrim> m_trims;
    std::vector<RowCounts> m_counts;
    std::vector<uint64_t> m_vertexBase, m_triangleBase;
    TriangleMesh* m_mesh = nullptr;
};

Result<TriangleMesh> mc33(const Volume& volume, const IsoOptions& options, detail::Mc33Slab* seams) {
    using R = Result<TriangleMesh>;
    if (auto reason = detail::invalidIsoInputReason(volume, options.level)) return R::failure(*reason);
    const auto& dims = volume.dims();
    if (dims[0] >= std::numeric_limits<int32_t>::max()) return R::failure("rows longer than 2^31 samples are not supported");
    if (auto reason = detail::degenerateSliceReason(volume)) return R::failure(*reason);

    const int threads = options.threads;
    bool cancel = false;
    TriangleMesh mesh;
    std::string error;
    std::atomic<uint64_t> ambiguous{0}, tests{0}, tunnels{0}, interior{0};
    volume.visit([&](const auto* data) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
        FlyingEdges33<T> engine(volume, data, options, seams);
        cancel = !forEachSlice(threads, dims[2], [&](int64_t k) { engine.classifySlice(k); }, options, 0.0, 0.15);
        if (cancel) return;
        cancel = !forEachSlice(threads, engine.workUnits(), [&](int64_t unit) {
            IsoStatistics unused;
            engine.template walk<false>(unit, unused);
        }, options, 0.15, 0.5);
        if (cancel) return;
        uint64_t vertices = 0, triangles = 0;
        if (!engine.prefixSums(vertices, triangles)) {
            error = "the isosurface has more than 4 billion vertices";
            return;
        }
        if (triangles == 0) return;
        if (auto ok = options.budget.check(vertices * (options.normals ? 24u : 12u) + triangles * 12u, 1, "the isosurface mesh"); !ok) {
            error = ok.errorText();
            return;
        }
        // The three arrays are zero-filled (and their pages faulted in) at once, one a task.
        geom::ParallelOptions allocate;
        allocate.threads = threads;
        geom::parallelFor(3, [&](int64_t a0, int64_t a1) {
            for (int64_t a = a0; a < a1; ++a) {
                if (a == 0) resizeOutput(mesh.positions, vertices);
                else if (a == 1 && options.normals) resizeOutput(mesh.normals, vertices);
                else if (a == 2) resizeOutput(mesh.triangles, triangles);
            }
            return true;
        }, allocate);
        engine.setOutput(&mesh);
        cancel = !forEachSlice(threads, engine.workUnits(), [&](int64_t unit) {
            IsoStatistics local;
            engine.template walk<true>(unit, local);
            ambiguous += local.ambiguousCells;
            tests += local.interiorTests;
            tunnels += local.tunnels;
            interior += local.interiorVertices;
        }, options, 0.5, 1.0);
    });
    if (!error.empty()) return R::failure(error);
    if (cancel || (options.progress && !options.progress(1.0))) return R::failure("cancelled");
    if (mesh.triangles.empty()) {
        // No cut edge at all: say why when the level misses the data (checked only now, so the
        // common case pays no extra pass over the voxels).
        if (auto reason = detail::emptySurfaceReason(volume, options.level)) return R::failure(*reason);
    }
    if (options.statistics) *options.statistics = {ambiguous.load(), tests.load(), tunnels.load(), interior.load()};
    return mesh;
}

}  // namespace

Result<TriangleMesh> extractIsosurface(const Volume& volume, const IsoOptions& options) {
    if (options.method == IsoMethod::MarchingCubes) return marchingCubes(volume, options);
    return mc33(volume, options, nullptr);
}

Result<TriangleMesh> detail::mc33Slab(const Volume& slab, const IsoOptions& options, Mc33Slab& seams) {
    seams.firstPlane.clear();
    seams.lastPlane.clear();
    return mc33(slab, options, &seams);
}

}  // namespace isolab::volume
