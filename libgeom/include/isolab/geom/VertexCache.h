#pragma once
/// @file VertexCache.h
/// @brief The post-transform vertex cache of course notes 2.2.3: a FIFO of the most recently
/// transformed vertices (twenty on the cards the notes describe). A vertex is transformed only on a
/// cache miss, so the order of an indexed triangle list sets the geometry work.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "isolab/geom/TriangleStrips.h"

namespace isolab::geom {

inline constexpr int kDefaultVertexCacheSize = 20;

/// Average cache miss ratio (ACMR): vertices transformed per triangle when the triangle list is
/// drawn through a FIFO cache of @p cacheSize entries. 3 for unindexed triangles; about 0.5 is the
/// limit for large regular meshes (V ≈ F / 2).
double verticesPerTriangle(std::span<const std::array<std::uint32_t, 3>> triangles, std::size_t vertexCount,
                           int cacheSize = kDefaultVertexCacheSize);

/// The same for strips, whose index streams go through the cache strip after strip.
double verticesPerTriangle(std::span<const TriangleStrip> strips, std::size_t vertexCount,
                           int cacheSize = kDefaultVertexCacheSize);

/// Reorders the triangles for a FIFO cache of @p cacheSize entries by Tipsify (Sander, Nehab,
/// Barczak: "Fast triangle reordering for vertex locality and reduced overdraw", SIGGRAPH 2007):
/// fan around a focus vertex, then move to the neighbour that will still be in the cache and has
/// the most triangles left; O(F) time. The triangle set (and each triangle's winding) is unchanged.
std::vector<std::array<std::uint32_t, 3>> optimiseVertexCache(std::span<const std::array<std::uint32_t, 3>> triangles,
                                                              std::size_t vertexCount, int cacheSize = kDefaultVertexCacheSize);

}  // namespace isolab::geom
