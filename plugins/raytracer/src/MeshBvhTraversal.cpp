// The 4-wide triangle BVH's queries (see MeshBvh.h): four slab tests and four watertight triangle
// tests at once in 4-lane float vectors (GCC/Clang vector extensions: SSE on x86-64, NEON elsewhere,
// no AVX assumed), candidates confirmed by Möller–Trumbore in double.
#include "MeshBvh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace isolab::raytracer {

namespace {

using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));

F4 splat(float x) { return F4{x, x, x, x}; }
F4 load(const float* p) {
    F4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
/// min/max that return @p b when either is NaN (minps/maxps): a NaN slab distance (0 × ∞) drops out.
F4 vmin(F4 a, F4 b) { return a < b ? a : b; }
F4 vmax(F4 a, F4 b) { return a > b ? a : b; }
int bits(I4 m) {
#if defined(__SSE2__)
    return _mm_movemask_ps(reinterpret_cast<__m128>(m));
#else
    return (m[0] & 1) | (m[1] & 1) << 1 | (m[2] & 1) << 2 | (m[3] & 1) << 3;
#endif
}

/// 1 + 2γ₃ (γₙ = nε / (1 − nε), ε = 2⁻²⁴): the slab exit's growth that covers the float rounding
/// of (bound − origin) × inverse direction (pbrt-v3, Bounds3::IntersectP).
constexpr float kExitGrowth = 1.0f + 2.0f * (3.0f * 0x1.0p-24f) / (1.0f - 3.0f * 0x1.0p-24f);
/// The slack of the float triangle test's t against the double bounds: a candidate within it is
/// decided in double.
constexpr float kLooseHigh = 1.0f + 0x1.0p-12f, kLooseLow = 0.5f;

/// What every test of one ray shares.
struct RayData {
    // Slab tests: the float origin and inverse direction, and per axis which bound is met first.
    F4 origin[3], inverse[3];
    int nearSide[3];
    // The watertight test: kz the dominant axis, (kx, ky) the others in the order that keeps the
    // winding; the shear that maps the direction to +z.
    int kx, ky, kz;
    F4 ox, oy, oz, sx, sy, sz;
};

RayData prepare(const Ray& ray) {
    RayData r;
    const double o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
    const double d[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
    for (int a = 0; a < 3; ++a) {
        r.origin[a] = splat(static_cast<float>(o[a]));
        const float inv = static_cast<float>(1 / d[a]);
        r.inverse[a] = splat(inv);
        r.nearSide[a] = std::signbit(inv) ? 1 : 0;
    }
    r.kz = std::abs(d[0]) >= std::abs(d[1]) ? (std::abs(d[0]) >= std::abs(d[2]) ? 0 : 2) : (std::abs(d[1]) >= std::abs(d[2]) ? 1 : 2);
    r.kx = (r.kz + 1) % 3;
    r.ky = (r.kx + 1) % 3;
    if (d[r.kz] < 0) std::swap(r.kx, r.ky);
    r.ox = r.origin[r.kx];
    r.oy = r.origin[r.ky];
    r.oz = r.origin[r.kz];
    r.sx = splat(static_cast<float>(d[r.kx] / d[r.kz]));
    r.sy = splat(static_cast<float>(d[r.ky] / d[r.kz]));
    r.sz = splat(static_cast<float>(1 / d[r.kz]));
    return r;
}

/// The edge function x₁y₂ − y₁x₂ again in double (products of floats are exact there), with its
/// sign kept in float: the watertight test's fallback where the float value is 0.
float edgeInDouble(float x1, float y1, float x2, float y2) {
    const double e = static_cast<double>(x1) * y2 - static_cast<double>(y1) * x2;
    const auto f = static_cast<float>(e);
    if (f == 0 && e != 0) return std::copysign(std::numeric_limits<float>::denorm_min(), static_cast<float>(e > 0 ? 1 : -1));
    return f;
}

/// The lanes of @p p that the ray crosses with a float t in (tLow, tHigh) (Woop et al. 2013).
int packetCandidates(const MeshBvh::Packet& p, const RayData& r, F4 tLow, F4 tHigh) {
    const F4 az = load(p.vertex[0][r.kz]) - r.oz, bz = load(p.vertex[1][r.kz]) - r.oz, cz = load(p.vertex[2][r.kz]) - r.oz;
    const F4 ax = load(p.vertex[0][r.kx]) - r.ox - r.sx * az, ay = load(p.vertex[0][r.ky]) - r.oy - r.sy * az;
    const F4 bx = load(p.vertex[1][r.kx]) - r.ox - r.sx * bz, by = load(p.vertex[1][r.ky]) - r.oy - r.sy * bz;
    const F4 cx = load(p.vertex[2][r.kx]) - r.ox - r.sx * cz, cy = load(p.vertex[2][r.ky]) - r.oy - r.sy * cz;
    F4 u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
    const F4 zero = splat(0);
    if (const int ties = bits((u == zero) | (v == zero) | (w == zero))) {
        for (int lane = 0; lane < 4; ++lane)
            if ((ties >> lane) & 1) {
                u[lane] = edgeInDouble(cx[lane], cy[lane], bx[lane], by[lane]);
                v[lane] = edgeInDouble(ax[lane], ay[lane], cx[lane], cy[lane]);
                w[lane] = edgeInDouble(bx[lane], by[lane], ax[lane], ay[lane]);
            }
    }
    const I4 outside = ((u < zero) | (v < zero) | (w < zero)) & ((u > zero) | (v > zero) | (w > zero));
    const F4 det = u + v + w;
    const F4 t = (u * az + v * bz + w * cz) * r.sz / det;
    return bits(~outside & (det != zero) & (t > tLow) & (t < tHigh));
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

}  // namespace

/// Front-to-back traversal; accept(id, t, u, v, tMaxF) gets every candidate whose double t exceeds
/// tMin (the caller checks its upper bound), may lower the float bound tMaxF that prunes the rest, and
/// returns false to stop.
template <class Accept>
void MeshBvh::walk(const Ray& ray, double tMin, Accept&& accept) const {
    if (m_nodes.empty()) return;
    const RayData r = prepare(ray);
    const float tMinF = roundDown(tMin);
    const F4 tLow = splat(tMinF > 0 ? kLooseLow * tMinF : 2 * tMinF);
    float tMaxF = roundUp(ray.tMax);
    std::uint32_t stack[256];
    float stackEntry[256];
    int top = 0;
    std::uint32_t current = 0;
    for (;;) {
        if (!(current & kLeaf)) {
            const Node& n = m_nodes[current];
            F4 t0 = splat(tMinF), exit = splat(std::numeric_limits<float>::infinity());
            for (int a = 0; a < 3; ++a) {
                t0 = vmax((load(n.bounds[r.nearSide[a]][a]) - r.origin[a]) * r.inverse[a], t0);
                exit = vmin((load(n.bounds[1 - r.nearSide[a]][a]) - r.origin[a]) * r.inverse[a], exit);
            }
            const F4 t1 = vmin(exit * kExitGrowth, splat(tMaxF));
            int mask = bits(t0 <= t1);
            if (mask) {
                std::uint32_t child[4];
                float entry[4];
                int k = 0;
                for (; mask; mask &= mask - 1, ++k) {
                    const int i = std::countr_zero(static_cast<unsigned>(mask));
                    child[k] = n.child[i];
                    entry[k] = t0[i];
                    // Insertion by entry, nearest first.
                    for (int j = k; j > 0 && entry[j] < entry[j - 1]; --j) {
                        std::swap(entry[j], entry[j - 1]);
                        std::swap(child[j], child[j - 1]);
                    }
                }
                for (int j = k - 1; j > 0; --j) {
                    stack[top] = child[j];
                    stackEntry[top++] = entry[j];
                }
                current = child[0];
                continue;
            }
        } else {
            const std::uint32_t first = current & kOffsetMask, last = first + ((current & ~kLeaf) >> kCountShift);
            for (std::uint32_t p = first; p <= last; ++p) {
                const Packet& packet = m_packets[p];
                for (int lanes = packetCandidates(packet, r, tLow, splat(tMaxF * kLooseHigh)); lanes; lanes &= lanes - 1) {
                    const int lane = std::countr_zero(static_cast<unsigned>(lanes));
                    double t = 0, u = 0, v = 0;
                    if (exactHit(packet, lane, ray, t, u, v) && t > tMin && !accept(packet.id[lane], t, u, v, tMaxF)) return;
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

bool MeshBvh::closest(const Ray& ray, double tMin, Hit& hit) const {
    double best = ray.tMax;
    bool found = false;
    walk(ray, tMin, [&](std::uint32_t id, double t, double u, double v, float& tMaxF) {
        if (t < best) {
            best = t;
            hit = {id, t, u, v};
            found = true;
            tMaxF = roundUp(t);
        }
        return true;
    });
    return found;
}

bool MeshBvh::any(const Ray& ray, double tMin) const {
    bool found = false;
    walk(ray, tMin, [&](std::uint32_t, double t, double, double, float&) {
        found = t < ray.tMax;
        return !found;
    });
    return found;
}

void MeshBvh::all(const Ray& ray, double tMin, std::vector<Hit>& out) const {
    walk(ray, tMin, [&](std::uint32_t id, double t, double u, double v, float&) {
        if (t < ray.tMax) out.push_back({id, t, u, v});
        return true;
    });
}

}  // namespace isolab::raytracer
