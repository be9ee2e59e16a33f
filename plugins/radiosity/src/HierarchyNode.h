#pragma once
/// @file HierarchyNode.h
/// @brief The pieces of hierarchical radiosity (Hierarchical.cpp) that are plain geometry and data:
/// the nodes of the patch hierarchies (4-way midpoint splits), their links, the sample hashing and
/// the point-to-node form factor. Internal to the radiosity core.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>

#include "FormFactors.h"
#include "RadiosityModel.h"

namespace isolab::radiosity::hierarchy {

constexpr std::uint32_t kNone = 0xffffffffu;

inline std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
inline double unit(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

/// The four children of @p t by its edge midpoints (the corners' three, then the middle one),
/// wound as @p t; each has half its size.
inline std::array<Triangle, 4> quarters(const Triangle& t) {
    const Point3 ab = lerp(t.a, t.b, 0.5), bc = lerp(t.b, t.c, 0.5), ca = lerp(t.c, t.a, 0.5);
    return {{{t.a, ab, ca}, {ab, t.b, bc}, {ca, bc, t.c}, {ab, bc, ca}}};
}

/// Centroids of the 4^level pieces of @p t's midpoint subdivision (level 0, 1 or 2) into @p out.
inline int pieceCentres(const Triangle& t, int level, Point3* out) {
    if (level == 0) {
        out[0] = t.centroid();
        return 1;
    }
    int count = 0;
    for (const Triangle& piece : quarters(t)) count += pieceCentres(piece, level - 1, out + count);
    return count;
}

/// The radius of the sphere about the centroid through the farthest corner.
inline double radiusOf(const Triangle& t) {
    const Point3 c = t.centroid();
    return std::sqrt(std::max({lengthSquared(t.a - c), lengthSquared(t.b - c), lengthSquared(t.c - c)}));
}

/// A node of a patch hierarchy: a triangle of the 4-way midpoint subdivision of its patch.
struct Node {
    Triangle tri;
    Vector3 normal;
    double area = 0;
    double radius = 0;
    std::uint32_t surface = 0;
    std::uint32_t firstChild = kNone;  ///< the four children are consecutive
    std::uint64_t key = 0;             ///< the node's place in its hierarchy, hashed (seeds its samples)
    Rgb source;                        ///< E' = E + rho H_direct at the centroid (used at leaves)
    Rgb b;                             ///< radiosity (inner nodes: the area average of the leaves)
    Rgb shown;                         ///< what links carry from it: the average over its unburied leaves
    double brightest = 0;              ///< the largest luminance among its leaves
    Rgb gathered;                      ///< irradiance through its own links, this sweep
    double gatheredF = 0;              ///< the sum of its own links' form factors
    bool touched = false;              ///< other geometry crosses it (an object stands on it)
    bool leaf() const { return firstChild == kNone; }
};

/// A gathering link p <- q, stored with its receiver p.
struct Link {
    std::uint32_t from = 0;  ///< q
    float f = 0;             ///< F_pq, visibility included
    float oracle = 0;        ///< the form factor of the BF criterion (unoccluded where partly visible)
    bool partial = false;    ///< partly visible (see the file's comment)
};

/// A link being refined.
struct Candidate {
    std::uint32_t to = 0, from = 0;
    float f = 0, oracle = 0;
    bool partial = false;
};

/// Which child (0 to 3) of inner node @p n holds @p x (a point of its triangle): the corner
/// whose barycentric coordinate is at least 1/2, else the middle one (quarters()' order).
inline std::uint32_t childAt(const Node& n, const Point3& x) {
    const Triangle& t = n.tri;
    const Vector3 e1 = t.b - t.a, e2 = t.c - t.a, w = x - t.a;
    const double d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), w1 = dot(w, e1), w2 = dot(w, e2);
    const double det = d11 * d22 - d12 * d12;
    const double u = (d22 * w1 - d12 * w2) / det, v = (d11 * w2 - d12 * w1) / det;
    if (1 - u - v >= 0.5) return 0;
    if (u >= 0.5) return 1;
    if (v >= 0.5) return 2;
    return 3;
}

/// The unoccluded form factor from point @p x (normal @p n) to node @p q: the point-to-disc
/// estimate A cos cos / (pi r^2 + A) apart (centres at least three radii apart), the analytic
/// point-to-triangle value near.
inline double pointToNode(const Point3& x, const Vector3& n, const Node& q) {
    const Vector3 d = q.tri.centroid() - x;
    const double r2 = dot(d, d);
    if (r2 >= 9 * q.radius * q.radius) {
        const double cosP = dot(n, d), cosQ = -dot(q.normal, d);
        if (cosP <= 0 || cosQ <= 0) return 0;
        return q.area * cosP * cosQ / (r2 * (std::numbers::pi * r2 + q.area));
    }
    const Point3 corners[3] = {q.tri.a, q.tri.b, q.tri.c};
    return pointToPolygon(x, n, corners);
}

}  // namespace isolab::radiosity::hierarchy
