#pragma once
// Internal: where a vertex on a grid edge lies and which normal it gets, the one formula every
// isosurface path uses (reference marching cubes, the MC33 engine, the streamed slabs), so that
// a surface extracted in pieces equals the one extracted at once.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "isolab/volume/Volume.h"

namespace isolab::volume::detail {

/// Edge parameters this close to a corner are moved off it, so that samples equal to the level
/// (common in integer CT data) never collapse several vertices onto one point.
inline constexpr double kCornerGuard = 1e-3;

/// Parameter in [kCornerGuard, 1 - kCornerGuard] of the level between samples va (t = 0) and vb (t = 1).
inline double edgeParameter(double level, double va, double vb) {
    double t = (level - va) / (vb - va);
    if (!std::isfinite(t)) t = 0.5;  // a NaN neighbour: no better estimate
    return std::clamp(t, kCornerGuard, 1.0 - kCornerGuard);
}

/// Index bounds of the samples a gradient may read: [lo, hi] per axis (inclusive). Slabs of a
/// streamed volume pass their halo slices here, so their border slices get central differences.
struct SampleBounds {
    int64_t lo[3] = {0, 0, 0};
    int64_t hi[3] = {0, 0, 0};
};

/// Gradient at grid point (i, j, k) in patient space: central differences in index space (one-sided
/// at the bounds), through d(value)/d(patient) = J^-T d(value)/d(index). at(i, j, k) returns the
/// sample as a double.
template <class At>
Vec3d gridGradient(const At& at, const SampleBounds& bounds, const Mat3d& jacobianInverseT, int64_t i, int64_t j, int64_t k) {
    auto diff = [](int64_t lo, int64_t hi, double vlo, double vhi) { return hi > lo ? (vhi - vlo) / static_cast<double>(hi - lo) : 0.0; };
    const int64_t i0 = std::max(i - 1, bounds.lo[0]), i1 = std::min(i + 1, bounds.hi[0]);
    const int64_t j0 = std::max(j - 1, bounds.lo[1]), j1 = std::min(j + 1, bounds.hi[1]);
    const int64_t k0 = std::max(k - 1, bounds.lo[2]), k1 = std::min(k + 1, bounds.hi[2]);
    const Vec3d gIndex{diff(i0, i1, at(i0, j, k), at(i1, j, k)), diff(j0, j1, at(i, j0, k), at(i, j1, k)), diff(k0, k1, at(i, j, k0), at(i, j, k1))};
    return jacobianInverseT * gIndex;
}

/// Outward normal at parameter t of the edge from grid point a to b: the blend of the gradients at
/// both ends, negated (inside is >= level, so outward points down the gradient).
inline Vec3d edgeNormal(const Vec3d& gradientA, const Vec3d& gradientB, double t) {
    return geom::normalized(-(gradientA * (1.0 - t) + gradientB * t));
}

}  // namespace isolab::volume::detail
