#pragma once
// The grids of the segmentation tests: a volume of any voxel type on an anisotropic grid, tilted
// about the row axis and with slices missing, centred on the origin.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "TestSupport.h"

namespace isolab::test {

constexpr double kSegPi = 3.14159265358979323846;

/// A volume of type T and @p dims (before the @p gaps slices are removed) with @p spacing (mm, the
/// slice step along the normal), gantry tilt @p tiltDegrees, filled by f(patient position).
template <class T>
volume::Volume segmentationGrid(volume::Dims dims, std::array<double, 3> spacing, double tiltDegrees, const std::vector<int64_t>& gaps,
                                const std::function<double(const geom::Vec3d&)>& f) {
    const int64_t full = dims[2];
    dims[2] = full - static_cast<int64_t>(gaps.size());
    auto v = volume::Volume::allocate(dims, volume::ScalarTypeOf<T>::value);
    REQUIRE(v);
    auto& g = v->geometry;
    g.spacingMm = spacing;
    const double t = tiltDegrees * kSegPi / 180;
    g.direction = geom::Mat3d::fromColumns({1, 0, 0}, {0, 1, 0}, geom::normalized(geom::Vec3d{0, std::sin(t), std::cos(t)}));
    g.originMm = {-0.5 * spacing[0] * double(dims[0] - 1), -0.5 * spacing[1] * double(dims[1] - 1), -0.5 * spacing[2] * double(full - 1)};
    g.spacingMm[2] = spacing[2] / std::cos(t);  // the step along the tilted axis
    g.originMm.y -= 0.5 * double(full - 1) * g.spacingMm[2] * std::sin(t);  // the middle slice centred
    for (int64_t k = 0; !gaps.empty() && k < full; ++k)
        if (std::find(gaps.begin(), gaps.end(), k) == gaps.end())
            g.slicePositionsMm.push_back(g.originMm + g.direction.column(2) * (g.spacingMm[2] * double(k)));
    fillFromPatient<T>(*v, f);
    return std::move(*v);
}

}  // namespace isolab::test
