#pragma once
// A mesh of colour swatches for the tests of vertex colours in the views (the app's 3-D view,
// isolab-view): four quads in the plane y = 0, each 20 mm wide (x) and 20 mm high (z from -10 to
// 10), wound counter-clockwise seen from -y (a camera on the -y side looking at +y, z up, sees x to
// the right). Left to right: red, green, a grey whose sRGB code is 128, and a ramp from black (its
// left edge) to white (its right edge).
#include <array>
#include <cstdint>
#include <vector>

#include "isolab/geom/Srgb.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::test {

/// Each swatch's left edge (x, mm), left to right.
inline constexpr std::array<float, 4> kSwatchLeft{-45, -22.5f, 0, 22.5f};
inline constexpr float kSwatchWidth = 20;
enum Swatch { kRedSwatch, kGreenSwatch, kGreySwatch, kRampSwatch };
/// The 8-bit sRGB colour an unlit view must show at the middle of each plain swatch.
inline constexpr std::array<std::array<int, 3>, 3> kSwatchBytes{{{255, 0, 0}, {0, 255, 0}, {128, 128, 128}}};

/// x (mm) of the point a fraction @p t across swatch @p s.
inline float swatchX(Swatch s, float t = 0.5f) { return kSwatchLeft[s] + kSwatchWidth * t; }

inline geom::TriangleMesh swatchMesh() {
    const float grey = geom::linearFromSrgbByte(128);  // linear 0.2158605
    using C = std::array<float, 3>;
    const std::array<std::array<C, 2>, 4> colours{{{C{1, 0, 0}, C{1, 0, 0}},
                                                   {C{0, 1, 0}, C{0, 1, 0}},
                                                   {C{grey, grey, grey}, C{grey, grey, grey}},
                                                   {C{0, 0, 0}, C{1, 1, 1}}}};
    geom::TriangleMesh mesh;
    for (std::size_t s = 0; s < 4; ++s) {
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        const float x0 = kSwatchLeft[s], x1 = x0 + kSwatchWidth;
        mesh.positions.insert(mesh.positions.end(), {{x0, 0, -10}, {x1, 0, -10}, {x1, 0, 10}, {x0, 0, 10}});
        const auto& [left, right] = colours[s];
        mesh.colours.insert(mesh.colours.end(), {left, right, right, left});
        for (int i = 0; i < 4; ++i) mesh.normals.push_back({0, -1, 0});
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
    }
    return mesh;
}

}  // namespace isolab::test
