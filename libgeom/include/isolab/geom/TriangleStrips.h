#pragma once
/// @file TriangleStrips.h
/// @brief Triangle strips (course notes 2.2.2): each triangle after the first shares two vertices
/// with the previous one, so a strip of k triangles sends k + 2 indices instead of 3k.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// A strip: triangle i is (s[i], s[i+1], s[i+2]) for even i and (s[i+1], s[i], s[i+2]) for odd i,
/// so every triangle keeps the mesh's counter-clockwise winding.
using TriangleStrip = std::vector<std::uint32_t>;

/// Greedy strips over a triangle list (after SGI's tomesh): start from an unused triangle with the
/// fewest unused neighbours, try its three rotations and keep the longest walk across shared edges
/// that preserves the winding. Every triangle is in exactly one strip (isolated triangles are
/// strips of three indices). O(F log F).
std::vector<TriangleStrip> buildTriangleStrips(std::span<const std::array<std::uint32_t, 3>> triangles);

/// The triangles of the strips, in strip order (the index buffer a renderer without strips draws).
std::vector<std::array<std::uint32_t, 3>> trianglesFromStrips(std::span<const TriangleStrip> strips);

/// Indices sent for the strips: Σ (k + 2).
std::size_t stripIndexCount(std::span<const TriangleStrip> strips);

}  // namespace isolab::geom
