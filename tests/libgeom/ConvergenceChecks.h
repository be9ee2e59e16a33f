#pragma once
// Checks of a tessellation's convergence, shared by the primitive and sweep tests.
#include <catch2/catch.hpp>

#include <cstddef>
#include <vector>

namespace isolab::geom::test {

/// The relative volume and area errors of a tessellation at doubling resolutions fall by 4 per
/// doubling (second order, within @p epsilon relative), the finest volume error under 1e-3.
inline void checkQuadraticConvergence(const std::vector<double>& volumeErrors, const std::vector<double>& areaErrors, double epsilon) {
    for (std::size_t k = 1; k < volumeErrors.size(); ++k) {
        CAPTURE(k, volumeErrors[k - 1], volumeErrors[k], areaErrors[k - 1], areaErrors[k]);
        CHECK(volumeErrors[k - 1] / volumeErrors[k] == Approx(4).epsilon(epsilon));
        CHECK(areaErrors[k - 1] / areaErrors[k] == Approx(4).epsilon(epsilon));
    }
    CHECK(volumeErrors.back() < 1e-3);
}

}  // namespace isolab::geom::test
