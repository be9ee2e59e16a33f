#pragma once
// What the animation plugin's tests share: a two-joint BVH arm and an open tube to skin onto it.
#include <cmath>
#include <cstdint>
#include <string>

#include "isolab/geom/TriangleMesh.h"

namespace isolab::test {

/// A two-joint arm along +x: the shoulder at the origin (6 channels), the elbow 50 further (3),
/// its end site 50 beyond; @p frames are the two motion lines, 1 s apart (9 values each).
inline std::string armBvh(const std::string& frames = "0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 90 0 0\n") {
    return "HIERARCHY\nROOT Shoulder\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
           "  JOINT Elbow\n  {\n    OFFSET 50 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 50 0 0\n    }\n  }\n}\n"
           "MOTION\nFrames: 2\nFrame Time: 1\n" +
           frames;
}

/// An open tube along +x from @p x0 to x0 + length, @p rings rings of @p segments vertices (ring
/// by ring), with outward normals.
inline geom::TriangleMesh tube(double x0, double length, double radius, int rings, int segments) {
    geom::TriangleMesh m;
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            const double a = 2 * M_PI * s / segments, x = x0 + length * r / (rings - 1);
            m.positions.push_back({static_cast<float>(x), static_cast<float>(radius * std::cos(a)), static_cast<float>(radius * std::sin(a))});
            m.normals.push_back({0, static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))});
        }
    const auto n = static_cast<std::uint32_t>(segments);
    for (std::uint32_t r = 0; r + 1 < static_cast<std::uint32_t>(rings); ++r)
        for (std::uint32_t s = 0; s < n; ++s) {
            const std::uint32_t a = r * n + s, b = r * n + (s + 1) % n;
            m.triangles.push_back({a, b, b + n});
            m.triangles.push_back({a, b + n, a + n});
        }
    return m;
}

}  // namespace isolab::test
