#pragma once
#include "TempDir.h"
// Small meshes with known topology and geometry, built in code, for the libgeom tests.

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>

#include <unistd.h>

#include "isolab/geom/Math.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom::test {

inline std::uint32_t addVertex(TriangleMesh& mesh, const Vec3d& p) {
    mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

/// Three triangles on edge (0, 1), a non-manifold edge: {0, 1, 2}, {1, 0, 3} and {0, 1, 4} over five
/// vertices.
inline TriangleMesh threeTrianglesOnOneEdge() {
    TriangleMesh mesh;
    addVertex(mesh, {0, 0, 0});
    addVertex(mesh, {1, 0, 0});
    addVertex(mesh, {0.5, 1, 0});
    addVertex(mesh, {0.5, -1, 0.5});
    addVertex(mesh, {0.5, 0, 1});
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    return mesh;
}

/// Octahedron with vertices at offset ± radius along the axes, outward winding.
/// Area 4√3 r², volume 4/3 r³, centroid = offset.
inline TriangleMesh octahedron(double radius = 1, Vec3d offset = {}) {
    TriangleMesh mesh;
    for (int axis = 0; axis < 3; ++axis)
        for (double sign : {1.0, -1.0}) {
            Vec3d p;
            p[axis] = sign * radius;
            addVertex(mesh, offset + p);
        }
    // Vertex 2 * axis is +axis, 2 * axis + 1 is -axis.
    for (std::uint32_t sx = 0; sx < 2; ++sx)
        for (std::uint32_t sy = 0; sy < 2; ++sy)
            for (std::uint32_t sz = 0; sz < 2; ++sz) {
                const std::uint32_t a = sx, b = 2 + sy, c = 4 + sz;
                if ((sx + sy + sz) % 2 == 0) mesh.triangles.push_back({a, b, c});
                else mesh.triangles.push_back({a, c, b});
            }
    return mesh;
}

/// Axis-aligned box [lo, hi] as 12 outward triangles; appended to @p mesh.
inline void appendBox(TriangleMesh& mesh, Vec3d lo, Vec3d hi) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) addVertex(mesh, {i ? hi.x : lo.x, j ? hi.y : lo.y, k ? hi.z : lo.z});
    // Vertex i + 2j + 4k; quads counter-clockwise seen from outside.
    const std::uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& q : quads) {
        mesh.triangles.push_back({base + q[0], base + q[1], base + q[2]});
        mesh.triangles.push_back({base + q[0], base + q[2], base + q[3]});
    }
}

inline TriangleMesh box(Vec3d lo, Vec3d hi) {
    TriangleMesh mesh;
    appendBox(mesh, lo, hi);
    return mesh;
}

/// Closed tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward winding; volume 1/6.
inline TriangleMesh tetrahedron() {
    TriangleMesh mesh;
    addVertex(mesh, {0, 0, 0});
    addVertex(mesh, {1, 0, 0});
    addVertex(mesh, {0, 1, 0});
    addVertex(mesh, {0, 0, 1});
    mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    return mesh;
}

/// Closed cone: apex vertex @p apex (index in mesh), base circle of @p segments around baseCentre
/// in the plane z = baseCentre.z, with a fan cap. Outward winding when the apex is above the base
/// (@p apexAbove) or below it.
inline void appendCone(TriangleMesh& mesh, std::uint32_t apex, Vec3d baseCentre, double radius, int segments,
                       bool apexAbove) {
    const auto centre = addVertex(mesh, baseCentre);
    const auto first = static_cast<std::uint32_t>(mesh.positions.size());
    for (int i = 0; i < segments; ++i) {
        const double a = 2 * kPi * i / segments;
        addVertex(mesh, baseCentre + Vec3d{radius * std::cos(a), radius * std::sin(a), 0});
    }
    for (int i = 0; i < segments; ++i) {
        const std::uint32_t p = first + static_cast<std::uint32_t>(i);
        const std::uint32_t q = first + static_cast<std::uint32_t>((i + 1) % segments);
        if (apexAbove) {
            mesh.triangles.push_back({apex, p, q});
            mesh.triangles.push_back({centre, q, p});
        } else {
            mesh.triangles.push_back({apex, q, p});
            mesh.triangles.push_back({centre, p, q});
        }
    }
}

/// UV sphere: @p rings latitude bands, @p segments longitudes, single pole vertices; closed,
/// outward winding, vertex normals set.
inline TriangleMesh uvSphere(double radius, int rings, int segments, Vec3d centre = {}) {
    TriangleMesh mesh;
    const auto vertex = [&](const Vec3d& unit) {
        addVertex(mesh, centre + unit * radius);
        mesh.normals.push_back({static_cast<float>(unit.x), static_cast<float>(unit.y), static_cast<float>(unit.z)});
        return static_cast<std::uint32_t>(mesh.positions.size() - 1);
    };
    const std::uint32_t north = vertex({0, 0, 1});
    for (int r = 1; r < rings; ++r) {
        const double theta = kPi * r / rings;
        for (int s = 0; s < segments; ++s) {
            const double phi = 2 * kPi * s / segments;
            vertex({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
        }
    }
    const std::uint32_t south = vertex({0, 0, -1});
    const auto ringVertex = [&](int r, int s) {
        return static_cast<std::uint32_t>(1 + (r - 1) * segments + (s % segments));
    };
    for (int s = 0; s < segments; ++s) mesh.triangles.push_back({north, ringVertex(1, s), ringVertex(1, s + 1)});
    for (int r = 1; r + 1 < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            const auto a = ringVertex(r, s), b = ringVertex(r + 1, s), c = ringVertex(r + 1, s + 1), d = ringVertex(r, s + 1);
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({a, c, d});
        }
    for (int s = 0; s < segments; ++s)
        mesh.triangles.push_back({south, ringVertex(rings - 1, s + 1), ringVertex(rings - 1, s)});
    return mesh;
}

/// The whole file as bytes (empty when it cannot be read).
inline std::string readFileBytes(const std::filesystem::path& path) {
    std::string bytes;
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        char chunk[1 << 14];
        std::size_t n;
        while ((n = std::fread(chunk, 1, sizeof(chunk), f)) > 0) bytes.append(chunk, n);
        std::fclose(f);
    }
    return bytes;
}

inline void writeFileBytes(const std::filesystem::path& path, const std::string& bytes) {
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(bytes.data(), 1, bytes.size(), f);
        std::fclose(f);
    }
}

using TempFolder = isolab::test::TempDir;

}  // namespace isolab::geom::test
