#pragma once
/// @file MeshBvhWalk.h
/// @brief The wide triangle BVH's queries (see MeshBvh.h), written once for W = 4 and 8 children:
/// W slab tests and four watertight triangle tests at once in GCC/Clang vector extensions. Included
/// by MeshBvhTraversal.cpp (W = 4: SSE2, the x86-64 baseline, or NEON) and MeshBvhTraversalAvx2.cpp
/// (W = 8, compiled for AVX2 and called only where the CPU has it). Everything here has internal
/// linkage, so the two instruction sets never meet in one symbol; both files are compiled without
/// floating-point contraction, which would break the watertight test's exact antisymmetry.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "MeshBvh.h"

namespace isolab::raytracer {

namespace detail {
/// The 8-wide queries, compiled for AVX2 (MeshBvhTraversalAvx2.cpp); call only where
/// cpuRunsAvx2().
bool cpuRunsAvx2();
bool closestWide8(const MeshBvh::Node<8>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin, MeshBvh::Hit& hit);
bool anyWide8(const MeshBvh::Node<8>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin);
void allWide8(const MeshBvh::Node<8>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin, std::vector<MeshBvh::Hit>& out);
}  // namespace detail

namespace {

template <int W>
struct Lanes;
template <>
struct Lanes<4> {
    using F = float __attribute__((vector_size(16)));
    using I = std::int32_t __attribute__((vector_size(16)));
    using Unaligned = float __attribute__((vector_size(16), aligned(4), may_alias));
};
template <>
struct Lanes<8> {
    using F = float __attribute__((vector_size(32)));
    using I = std::int32_t __attribute__((vector_size(32)));
    using Unaligned = float __attribute__((vector_size(32), aligned(4), may_alias));
};
using F4 = Lanes<4>::F;
using I4 = Lanes<4>::I;

template <int W>
typename Lanes<W>::F splat(float x) {
    if constexpr (W == 4) return F4{x, x, x, x};  // one broadcast (a lane loop becomes inserts)
    else return typename Lanes<8>::F{x, x, x, x, x, x, x, x};
}
/// An unaligned vector load (through memcpy GCC copies via the stack).
template <int W>
typename Lanes<W>::F load(const float* p) {
    return *reinterpret_cast<const typename Lanes<W>::Unaligned*>(p);
}
/// min/max that return @p b when either is NaN (minps/maxps): a NaN slab distance (0 × ∞) drops out.
template <class V>
V vmin(V a, V b) {
    return a < b ? a : b;
}
template <class V>
V vmax(V a, V b) {
    return a > b ? a : b;
}
int bits(I4 m) {
#if defined(__SSE2__)
    return _mm_movemask_ps(reinterpret_cast<__m128>(m));
#else
    return (m[0] & 1) | (m[1] & 1) << 1 | (m[2] & 1) << 2 | (m[3] & 1) << 3;
#endif
}
[[maybe_unused]] int bits(Lanes<8>::I m) {
#if defined(ISOLAB_RT_WALK_AVX2)  // a target pragma does not define __AVX__
    return _mm256_movemask_ps(reinterpret_cast<__m256>(m));
#else
    int b = 0;
    for (int i = 0; i < 8; ++i) b |= (m[i] & 1) << i;
    return b;
#endif
}

/// 1 + 2γ₃ (γₙ = nε / (1 − nε), ε = 2⁻²⁴): the slab exit's growth that covers the float rounding
/// of (bound − origin) × inverse direction (pbrt-v3, Bounds3::IntersectP).
constexpr float kExitGrowth = 1.0f + 2.0f * (3.0f * 0x1.0p-24f) / (1.0f - 3.0f * 0x1.0p-24f);
/// The slack of the float triangle test's t against the double bounds: a candidate within it is
/// decided in double.
constexpr float kLooseHigh = 1.0f + 0x1.0p-12f, kLooseLow = 0.5f;

/// What every test of one ray shares.
template <int W>
struct RayData {
    using F = typename Lanes<W>::F;
    // Slab tests: the float origin and inverse direction, and per axis which bound is met first.
    F origin[3], inverse[3];
    int nearSide[3];
    // The watertight test: kz the dominant axis, (kx, ky) the others in the order that keeps the
    // winding; the shear that maps the direction to +z.
    int kx, ky, kz;
    F4 ox, oy, oz, sx, sy, sz;
};

template <int W>
[[gnu::always_inline]] inline RayData<W> prepare(const Ray& ray) {
    RayData<W> r;
    // In float (one divide for the three inverses): the slab test's error bound assumes a float
    // inverse of the float direction, and any shear is watertight as long as every triangle of the
    // ray uses the same one.
    const float o[3] = {static_cast<float>(ray.origin.x), static_cast<float>(ray.origin.y), static_cast<float>(ray.origin.z)};
    const float d[3] = {static_cast<float>(ray.direction.x), static_cast<float>(ray.direction.y), static_cast<float>(ray.direction.z)};
    const F4 inverse = F4{1, 1, 1, 1} / F4{d[0], d[1], d[2], 1};
    for (int a = 0; a < 3; ++a) {
        r.origin[a] = splat<W>(o[a]);
        r.inverse[a] = splat<W>(inverse[a]);
        r.nearSide[a] = std::signbit(inverse[a]) ? 1 : 0;
    }
    const float ax = std::abs(d[0]), ay = std::abs(d[1]), az = std::abs(d[2]);
    r.kz = ax >= ay ? (ax >= az ? 0 : 2) : (ay >= az ? 1 : 2);
    r.kx = r.kz == 2 ? 0 : r.kz + 1;
    r.ky = r.kx == 2 ? 0 : r.kx + 1;
    if (d[r.kz] < 0) std::swap(r.kx, r.ky);
    r.ox = splat<4>(o[r.kx]);
    r.oy = splat<4>(o[r.ky]);
    r.oz = splat<4>(o[r.kz]);
    const float sz = inverse[r.kz];
    r.sx = splat<4>(d[r.kx] * sz);
    r.sy = splat<4>(d[r.ky] * sz);
    r.sz = splat<4>(sz);
    return r;
}

/// The edge function x₁y₂ − y₁x₂ again in double (products of floats are exact there), with its
/// sign kept in float: the watertight test's fallback where the float value is 0.
float edgeInDouble(float x1, float y1, float x2, float y2) {
    const double e = static_cast<double>(x1) * y2 - static_cast<double>(y1) * x2;
    const auto f = static_cast<float>(e);
    if (f == 0 && e != 0) return e > 0 ? std::numeric_limits<float>::denorm_min() : -std::numeric_limits<float>::denorm_min();
    return f;
}

/// The lanes of @p p that the ray crosses with a float t in (tLow, tHigh) (Woop et al. 2013).
template <int W>
[[gnu::always_inline]] inline int packetCandidates(const MeshBvh::Packet& p, const RayData<W>& r, F4 tLow, F4 tHigh) {
    const F4 az = load<4>(p.vertex[0][r.kz]) - r.oz, bz = load<4>(p.vertex[1][r.kz]) - r.oz, cz = load<4>(p.vertex[2][r.kz]) - r.oz;
    const F4 ax = load<4>(p.vertex[0][r.kx]) - r.ox - r.sx * az, ay = load<4>(p.vertex[0][r.ky]) - r.oy - r.sy * az;
    const F4 bx = load<4>(p.vertex[1][r.kx]) - r.ox - r.sx * bz, by = load<4>(p.vertex[1][r.ky]) - r.oy - r.sy * bz;
    const F4 cx = load<4>(p.vertex[2][r.kx]) - r.ox - r.sx * cz, cy = load<4>(p.vertex[2][r.ky]) - r.oy - r.sy * cz;
    F4 u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
    const F4 zero = splat<4>(0);
    if (const int ties = bits((u == zero) | (v == zero) | (w == zero))) {
        for (int lane = 0; lane < 4; ++lane)
            if ((ties >> lane) & 1) {
                u[lane] = edgeInDouble(cx[lane], cy[lane], bx[lane], by[lane]);
                v[lane] = edgeInDouble(ax[lane], ay[lane], cx[lane], cy[lane]);
                w[lane] = edgeInDouble(bx[lane], by[lane], ax[lane], ay[lane]);
            }
    }
    const I4 outside = ((u < zero) | (v < zero) | (w < zero)) & ((u > zero) | (v > zero) | (w > zero));
    // t = T / det without the divide: T and det with det's sign taken off, compared against the
    // bounds scaled by |det| (det = 0 or NaN fails both).
    const F4 det = u + v + w;
    const I4 sign = reinterpret_cast<I4>(det) & std::numeric_limits<std::int32_t>::min();
    const F4 absDet = reinterpret_cast<F4>(reinterpret_cast<I4>(det) ^ sign);
    const F4 scaledT = reinterpret_cast<F4>(reinterpret_cast<I4>((u * az + v * bz + w * cz) * r.sz) ^ sign);
    return bits(~outside & (absDet > zero) & (scaledT > tLow * absDet) & (scaledT < tHigh * absDet));
}

/// Möller–Trumbore in double on lane @p lane of @p p (the same arithmetic as the tests' brute
/// force): t, u, v; false when the ray is parallel to the plane.
bool exactHit(const MeshBvh::Packet& p, int lane, const Ray& ray, double& t, double& u, double& v) {
    auto vertex = [&](int k) { return Point3{p.vertex[k][0][lane], p.vertex[k][1][lane], p.vertex[k][2][lane]}; };
    const Point3 a = vertex(0);
    const Vector3 e1 = vertex(1) - a, e2 = vertex(2) - a;
    const Vector3 pv = cross(ray.direction, e2);
    const double det = dot(e1, pv);
    if (det == 0) return false;
    const double inv = 1 / det;
    const Vector3 s = ray.origin - a;
    u = std::clamp(dot(s, pv) * inv, 0.0, 1.0);
    const Vector3 q = cross(s, e1);
    v = std::clamp(dot(ray.direction, q) * inv, 0.0, 1.0 - u);
    t = dot(e2, q) * inv;
    return true;
}

/// Every deferred child is fetched while the nearest is tested: the walk waits on memory more than
/// it computes.
template <int W>
void prefetch(const MeshBvh::Node<W>* nodes, const MeshBvh::Packet* packets, std::uint32_t ref) {
    if (ref == MeshBvh::kEmpty) return;
    const char* p = ref & MeshBvh::kLeaf ? reinterpret_cast<const char*>(packets + (ref & MeshBvh::kOffsetMask))
                                         : reinterpret_cast<const char*>(nodes + ref);
    for (std::size_t b = 0; b < std::max(sizeof(MeshBvh::Packet), sizeof(MeshBvh::Node<W>)); b += 64) __builtin_prefetch(p + b);
}

/// Traversal; accept(hit, tMaxF) gets every candidate whose double t exceeds tMin (the caller checks
/// its upper bound), may lower the float bound tMaxF that prunes the rest, and returns false to stop.
/// kNearestFirst: children in order of entry (closest hit); else in slot order (any and all hits,
/// whose bound never falls).
template <int W, bool kNearestFirst, class Accept>
void walk(const MeshBvh::Node<W>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin, Accept&& accept) {
    using F = typename Lanes<W>::F;
    using I = typename Lanes<W>::I;
    const RayData<W> r = prepare<W>(ray);
    const float tMinF = roundDown(tMin);
    const F4 tLow = splat<4>(tMinF > 0 ? kLooseLow * tMinF : 2 * tMinF);
    float tMaxF = roundUp(ray.tMax);
    const F tMinV = splat<W>(tMinF);
    // Depth: at most 61 binary levels plus the quarters of oversized leaves, W − 1 deferred each.
    constexpr int kStack = (W - 1) * 80;
    std::uint32_t stack[kStack];
    float stackEntry[kStack];
    int top = 0;
    std::uint32_t current = 0;
    for (;;) {
        if (!(current & MeshBvh::kLeaf)) {
            const MeshBvh::Node<W>& n = nodes[current];
            // A NaN exit on the first axis stays NaN and leaves only tMax: conservative.
            F t0 = tMinV, exit = (load<W>(n.bounds[1 - r.nearSide[0]][0]) - r.origin[0]) * r.inverse[0];
            for (int a = 0; a < 3; ++a) {
                t0 = vmax((load<W>(n.bounds[r.nearSide[a]][a]) - r.origin[a]) * r.inverse[a], t0);
                if (a > 0) exit = vmin((load<W>(n.bounds[1 - r.nearSide[a]][a]) - r.origin[a]) * r.inverse[a], exit);
            }
            const F t1 = vmin(exit * kExitGrowth, splat<W>(tMaxF));
            int mask = bits(I(t0 <= t1));
            if (mask && !(mask & (mask - 1))) {  // one child met, the common case deep in the tree
                current = n.child[std::countr_zero(static_cast<unsigned>(mask))];
                continue;
            }
            if (mask) {
                std::uint32_t child[W];
                float entry[W];
                int k = 0;
                for (; mask; mask &= mask - 1, ++k) {
                    const int i = std::countr_zero(static_cast<unsigned>(mask));
                    child[k] = n.child[i];
                    entry[k] = t0[i];
                    // Insertion by entry, nearest first.
                    for (int j = k; kNearestFirst && j > 0 && entry[j] < entry[j - 1]; --j) {
                        std::swap(entry[j], entry[j - 1]);
                        std::swap(child[j], child[j - 1]);
                    }
                }
                for (int j = k - 1; j > 0; --j) {
                    prefetch<W>(nodes, packets, child[j]);
                    stack[top] = child[j];
                    stackEntry[top++] = entry[j];
                }
                current = child[0];
                continue;
            }
        } else {
            const std::uint32_t first = current & MeshBvh::kOffsetMask, last = first + ((current & ~MeshBvh::kLeaf) >> MeshBvh::kCountShift);
            for (std::uint32_t p = first; p <= last; ++p) {
                const MeshBvh::Packet& packet = packets[p];
                for (int lanes = packetCandidates<W>(packet, r, tLow, splat<4>(tMaxF * kLooseHigh)); lanes; lanes &= lanes - 1) {
                    const int lane = std::countr_zero(static_cast<unsigned>(lanes));
                    double t = 0, u = 0, v = 0;
                    if (exactHit(packet, lane, ray, t, u, v) && t > tMin && !accept(MeshBvh::Hit{packet.id[lane], 4 * p + static_cast<std::uint32_t>(lane), t, u, v}, tMaxF)) return;
                }
            }
        }
        do {
            if (top == 0) return;
            --top;
        } while (stackEntry[top] > tMaxF);
        current = stack[top];
    }
}

template <int W>
bool closestHit(const MeshBvh::Node<W>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin, MeshBvh::Hit& hit) {
    double best = ray.tMax;
    bool found = false;
    walk<W, true>(nodes, packets, ray, tMin, [&](const MeshBvh::Hit& h, float& tMaxF) {
        if (h.t < best) {
            best = h.t;
            hit = h;
            found = true;
            tMaxF = roundUp(h.t);
        }
        return true;
    });
    return found;
}

template <int W>
bool anyHit(const MeshBvh::Node<W>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin) {
    bool found = false;
    walk<W, false>(nodes, packets, ray, tMin, [&](const MeshBvh::Hit& h, float&) {
        found = h.t < ray.tMax;
        return !found;
    });
    return found;
}

template <int W>
void allHits(const MeshBvh::Node<W>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin, std::vector<MeshBvh::Hit>& out) {
    walk<W, false>(nodes, packets, ray, tMin, [&](const MeshBvh::Hit& h, float&) {
        if (h.t < ray.tMax) out.push_back(h);
        return true;
    });
}

}  // namespace
}  // namespace isolab::raytracer
