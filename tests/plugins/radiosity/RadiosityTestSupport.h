#pragma once
// Scenes the radiosity tests share.
#include <utility>

#include "RadiosityModel.h"
#include "isolab/geom/Primitives.h"

namespace isolab::radiosity::test {

/// A closed box facing inwards (libgeom's box faces outwards: every triangle's winding flips),
/// of uniform reflectance and emission: the furnace.
inline Surface insideBox(double size, Rgb rho, Rgb emission, const char* name = "room") {
    Surface s;
    s.name = name;
    s.reflectance = rho;
    s.emission = emission;
    s.mesh = geom::box({.halfX = size / 2, .halfY = size / 2, .halfZ = size / 2});
    for (auto& t : s.mesh.triangles) std::swap(t[1], t[2]);
    return s;
}

}  // namespace isolab::radiosity::test
