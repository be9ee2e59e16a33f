#include "isolab/geom/TriangleStrips.h"

#include <algorithm>

namespace isolab::geom {

namespace {

constexpr std::uint32_t kNoTriangle = 0xffffffffu;

/// neighbour[3t + k]: the triangle across edge k (vertex k to k + 1) of triangle t, traversing it
/// the other way (so a strip continuing there keeps the winding), or kNoTriangle.
std::vector<std::uint32_t> edgeNeighbours(std::span<const std::array<std::uint32_t, 3>> tris) {
    struct Directed {
        std::uint64_t key;
        std::uint32_t corner;
        bool operator<(const Directed& o) const { return key < o.key || (key == o.key && corner < o.corner); }
    };
    std::vector<Directed> edges;
    edges.reserve(tris.size() * 3);
    for (std::size_t t = 0; t < tris.size(); ++t)
        for (int k = 0; k < 3; ++k)
            edges.push_back({(std::uint64_t{tris[t][k]} << 32) | tris[t][(k + 1) % 3], static_cast<std::uint32_t>(3 * t + k)});
    std::sort(edges.begin(), edges.end());
    std::vector<std::uint32_t> neighbour(tris.size() * 3, kNoTriangle);
    for (const auto& e : edges) {
        const std::uint64_t reverse = (e.key << 32) | (e.key >> 32);
        const auto it = std::lower_bound(edges.begin(), edges.end(), Directed{reverse, 0});
        if (it != edges.end() && it->key == reverse) neighbour[e.corner] = it->corner / 3;
    }
    return neighbour;
}

}  // namespace

std::vector<TriangleStrip> buildTriangleStrips(std::span<const std::array<std::uint32_t, 3>> tris) {
    const std::size_t f = tris.size();
    const std::vector<std::uint32_t> neighbour = edgeNeighbours(tris);
    std::vector<std::uint8_t> used(f, 0);
    std::vector<std::uint32_t> stamp(f, 0);
    std::uint32_t trial = 0;
    // Unused-neighbour counts in lazy buckets 0..3: strips start where the mesh is hardest to
    // reach later (SGI tomesh's heuristic), which leaves fewer one-triangle strips.
    std::vector<std::uint8_t> degree(f, 0);
    std::vector<std::uint32_t> buckets[4];
    for (std::size_t t = 0; t < f; ++t) {
        for (int k = 0; k < 3; ++k) degree[t] += neighbour[3 * t + k] != kNoTriangle ? 1 : 0;
        buckets[degree[t]].push_back(static_cast<std::uint32_t>(t));
    }
    for (auto& b : buckets) std::reverse(b.begin(), b.end());  // pop_back gives input order
    const auto across = [&](std::uint32_t t, std::uint32_t p, std::uint32_t q) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
            if ((a == p && b == q) || (a == q && b == p)) return neighbour[3 * t + k];
        }
        return kNoTriangle;
    };
    const auto third = [&](std::uint32_t t, std::uint32_t p, std::uint32_t q) {
        for (const auto v : tris[t])
            if (v != p && v != q) return v;
        return tris[t][0];
    };
    // Walks from triangle t rotated by r; returns the strip and its triangles (marked with stamp).
    std::vector<std::uint32_t> walkTris, bestTris;
    const auto walk = [&](std::uint32_t t, int r, TriangleStrip& strip) {
        ++trial;
        walkTris.clear();
        strip = {tris[t][r], tris[t][(r + 1) % 3], tris[t][(r + 2) % 3]};
        stamp[t] = trial;
        walkTris.push_back(t);
        std::uint32_t cur = t;
        for (;;) {
            const std::uint32_t p = strip[strip.size() - 2], q = strip.back();
            const std::uint32_t next = across(cur, p, q);
            if (next == kNoTriangle || used[next] || stamp[next] == trial) break;
            strip.push_back(third(next, p, q));
            stamp[next] = trial;
            walkTris.push_back(next);
            cur = next;
        }
    };
    std::vector<TriangleStrip> strips;
    TriangleStrip candidate, best;
    std::size_t remaining = f;
    while (remaining > 0) {
        std::uint32_t start = kNoTriangle;
        for (auto& b : buckets) {
            while (!b.empty() && (used[b.back()] || &b != &buckets[degree[b.back()]])) b.pop_back();
            if (!b.empty()) {
                start = b.back();
                break;
            }
        }
        if (start == kNoTriangle) break;
        best.clear();
        for (int r = 0; r < 3; ++r) {
            walk(start, r, candidate);
            if (candidate.size() > best.size()) {
                best.swap(candidate);
                bestTris.swap(walkTris);
            }
        }
        for (const auto t : bestTris) {
            used[t] = 1;
            --remaining;
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t n = neighbour[3 * t + k];
                if (n != kNoTriangle && !used[n] && degree[n] > 0) buckets[--degree[n]].push_back(n);
            }
        }
        strips.push_back(best);
    }
    return strips;
}

std::vector<std::array<std::uint32_t, 3>> trianglesFromStrips(std::span<const TriangleStrip> strips) {
    std::vector<std::array<std::uint32_t, 3>> out;
    for (const auto& s : strips)
        for (std::size_t i = 0; i + 2 < s.size(); ++i) {
            if (i % 2 == 0) out.push_back({s[i], s[i + 1], s[i + 2]});
            else out.push_back({s[i + 1], s[i], s[i + 2]});
        }
    return out;
}

std::size_t stripIndexCount(std::span<const TriangleStrip> strips) {
    std::size_t n = 0;
    for (const auto& s : strips) n += s.size();
    return n;
}

}  // namespace isolab::geom
