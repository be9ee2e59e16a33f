#include "isolab/geom/VertexCache.h"

#include <algorithm>

namespace isolab::geom {

namespace {

/// FIFO cache by insertion stamps: v is cached iff it was inserted among the last @p size misses.
class FifoCache {
public:
    FifoCache(std::size_t vertexCount, int size) : m_stamp(vertexCount, 0), m_size(static_cast<std::uint64_t>(std::max(1, size))) {}
    /// Sends @p v; true on a miss (the vertex is transformed).
    bool send(std::uint32_t v) {
        if (v >= m_stamp.size()) return true;
        if (m_stamp[v] != 0 && m_clock - m_stamp[v] < m_size) return false;
        m_stamp[v] = ++m_clock;
        return true;
    }

private:
    std::vector<std::uint64_t> m_stamp;
    std::uint64_t m_clock = 0, m_size;
};

}  // namespace

double verticesPerTriangle(std::span<const std::array<std::uint32_t, 3>> triangles, std::size_t vertexCount, int cacheSize) {
    if (triangles.empty()) return 0;
    FifoCache cache(vertexCount, cacheSize);
    std::size_t misses = 0;
    for (const auto& t : triangles)
        for (const auto v : t) misses += cache.send(v) ? 1 : 0;
    return static_cast<double>(misses) / static_cast<double>(triangles.size());
}

double verticesPerTriangle(std::span<const TriangleStrip> strips, std::size_t vertexCount, int cacheSize) {
    FifoCache cache(vertexCount, cacheSize);
    std::size_t misses = 0, triangles = 0;
    for (const auto& s : strips) {
        for (const auto v : s) misses += cache.send(v) ? 1 : 0;
        triangles += s.size() >= 2 ? s.size() - 2 : 0;
    }
    return triangles ? static_cast<double>(misses) / static_cast<double>(triangles) : 0;
}

std::vector<std::array<std::uint32_t, 3>> optimiseVertexCache(std::span<const std::array<std::uint32_t, 3>> triangles,
                                                              std::size_t vertexCount, int cacheSize) {
    const std::size_t f = triangles.size();
    const auto k = static_cast<std::int64_t>(std::max(3, cacheSize));
    // Vertex → triangles (compressed rows) and live triangle counts L.
    std::vector<std::uint32_t> offset(vertexCount + 1, 0);
    for (const auto& t : triangles)
        for (const auto v : t)
            if (v < vertexCount) ++offset[v + 1];
    for (std::size_t v = 0; v < vertexCount; ++v) offset[v + 1] += offset[v];
    std::vector<std::uint32_t> adjacency(offset.back());
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    std::vector<std::int32_t> live(vertexCount, 0);
    for (std::size_t t = 0; t < f; ++t)
        for (const auto v : triangles[t])
            if (v < vertexCount) {
                adjacency[fill[v]++] = static_cast<std::uint32_t>(t);
                ++live[v];
            }
    std::vector<std::int64_t> cacheTime(vertexCount, 0);
    std::vector<std::uint8_t> emitted(f, 0);
    std::vector<std::uint32_t> deadEnd;  // stack D of recently referenced vertices
    std::vector<std::uint32_t> candidates;
    std::vector<std::array<std::uint32_t, 3>> out;
    out.reserve(f);
    // Triangles with out-of-range indices cannot be placed by adjacency: keep them at the end.
    std::vector<std::uint32_t> invalid;
    for (std::size_t t = 0; t < f; ++t)
        for (const auto v : triangles[t])
            if (v >= vertexCount) {
                invalid.push_back(static_cast<std::uint32_t>(t));
                emitted[t] = 1;
                break;
            }
    std::int64_t time = k + 1;
    std::size_t cursor = 0;
    std::int64_t focus = vertexCount ? 0 : -1;
    while (focus >= 0) {
        candidates.clear();
        const auto fv = static_cast<std::size_t>(focus);
        // Fan: emit every remaining triangle around the focus vertex.
        for (std::uint32_t i = offset[fv]; i < offset[fv + 1]; ++i) {
            const std::uint32_t t = adjacency[i];
            if (emitted[t]) continue;
            emitted[t] = 1;
            out.push_back(triangles[t]);
            for (const auto v : triangles[t]) {
                deadEnd.push_back(v);
                candidates.push_back(v);
                --live[v];
                if (time - cacheTime[v] > k) cacheTime[v] = time++;
            }
        }
        // Next focus: the candidate still in the cache after its remaining fan is emitted, that
        // entered it earliest; otherwise a dead-end vertex, otherwise the next vertex in order.
        std::int64_t next = -1, bestPriority = -1;
        for (const auto v : candidates) {
            if (live[v] <= 0) continue;
            std::int64_t priority = 0;
            if (time - cacheTime[v] + 2 * live[v] <= k) priority = time - cacheTime[v];
            if (priority > bestPriority) {
                bestPriority = priority;
                next = v;
            }
        }
        if (next < 0) {
            while (!deadEnd.empty()) {
                const std::uint32_t d = deadEnd.back();
                deadEnd.pop_back();
                if (live[d] > 0) {
                    next = d;
                    break;
                }
            }
        }
        if (next < 0) {
            while (cursor < vertexCount && live[cursor] <= 0) ++cursor;
            if (cursor < vertexCount) next = static_cast<std::int64_t>(cursor);
        }
        focus = next;
    }
    for (const auto t : invalid) out.push_back(triangles[t]);
    return out;
}

}  // namespace isolab::geom
