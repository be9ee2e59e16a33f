#pragma once
// The sphere shared by the marching-cubes engines' tests (MarchingCubesTest, Mc33Test): radius
// 20 mm about (3.2, −7.5, 11) LPS mm in a 60 mm field, sampled on anisotropic, gantry-tilted and
// gapped grids, and the checks every engine's surface of it must pass.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/Volume.h"

namespace isolab::test {

struct SphereGrid {
    std::array<double, 3> spacing;  ///< mm, before the tilt stretches the slice step
    double tiltDegrees;
    bool gaps;                      ///< slices 5, 6 and 17 dropped: per-slice positions with two gaps
};

inline const std::vector<SphereGrid> kSphereGrids{{{1, 1, 1}, 0, false},
                                                 {{0.6, 0.7, 2.5}, 0, false},
                                                 {{0.6, 0.7, 2.5}, 15, false},
                                                 {{0.6, 0.7, 2.5}, 15, true},
                                                 {{0.9, 0.9, 1.25}, 0, true}};

inline constexpr double kSphereRadiusMm = 20;
inline const geom::Vec3d kSphereCentreMm{3.2, -7.5, 11.0};

/// The sphere (int16, 1000 inside, a 1.5-voxel ramp) on @p grid.
inline volume::Volume sphereOnGrid(const SphereGrid& grid) {
    using geom::Vec3d;
    const double step = grid.spacing[2];
    const volume::Dims dims{static_cast<int64_t>(60 / grid.spacing[0]), static_cast<int64_t>(60 / grid.spacing[1]),
                            static_cast<int64_t>(60 / step)};
    auto made = volume::Volume::allocate(dims, volume::ScalarType::Int16);
    REQUIRE(made);
    auto v = std::move(*made);
    v.geometry.spacingMm = grid.spacing;
    const double t = geom::radiansFromDegrees(grid.tiltDegrees);
    // Tilted gantry: slice planes tilted about x, slices stepping along z (the table).
    v.geometry.direction = geom::Mat3d::fromColumns({1, 0, 0}, {0, std::cos(t), -std::sin(t)}, {0, 0, 1});
    v.geometry.spacingMm[2] = step / std::cos(t);
    v.geometry.originMm = kSphereCentreMm - Vec3d{30, 30 * std::cos(t), 30};
    if (grid.gaps) {
        std::vector<Vec3d> positions;
        for (int64_t k = 0; positions.size() < static_cast<std::size_t>(dims[2]); ++k)
            if (k != 5 && k != 6 && k != 17) positions.push_back(v.geometry.originMm + Vec3d{0, 0, 1} * (double(k) * v.geometry.spacingMm[2] - 4.0));
        v.geometry.slicePositionsMm = positions;
    }
    const double ramp = 1.5 * std::max({grid.spacing[0], grid.spacing[1], v.geometry.spacingMm[2]});
    fillFromPatient<int16_t>(v, [&](const Vec3d& p) { return smoothSphere(p, kSphereCentreMm, kSphereRadiusMm, ramp); });
    return v;
}

/// The sphere's surface at level 500: one closed genus-0 piece with the analytic volume and area
/// (1 %), the centroid within 0.5 mm, every vertex within 0.6 mm of the sphere, and gradient
/// normals pointing outwards through the true geometry.
inline void checkSphereSurface(const geom::TriangleMesh& mesh) {
    using geom::Vec3d;
    const double radius = kSphereRadiusMm;
    const Vec3d centre = kSphereCentreMm;
    const auto topo = geom::analyseTopology(mesh);
    CHECK(topo.watertight());
    CHECK(topo.manifold());
    CHECK(topo.components == 1);
    CHECK(topo.eulerCharacteristic == 2);
    const double trueVolume = 4.0 / 3.0 * geom::kPi * radius * radius * radius;
    CHECK(geom::enclosedVolumeMm3(mesh) == Approx(trueVolume).epsilon(0.01));
    CHECK(geom::surfaceAreaMm2(mesh) == Approx(4 * geom::kPi * radius * radius).epsilon(0.01));
    CHECK(geom::norm(geom::enclosedCentroidMm(mesh) - centre) < 0.5);
    double worst = 0, worstNormal = 1;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const auto& p = mesh.positions[i];
        const Vec3d r = Vec3d{p[0], p[1], p[2]} - centre;
        worst = std::max(worst, std::abs(geom::norm(r) - radius));
        const auto& n = mesh.normals[i];
        worstNormal = std::min(worstNormal, geom::dot(geom::normalized(r), Vec3d{n[0], n[1], n[2]}));
    }
    CHECK(worst < 0.6);
    CHECK(worstNormal > 0.95);
}

}  // namespace isolab::test
