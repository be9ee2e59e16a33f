#pragma once
// Internal: the marching-cubes case table, derived from face rules rather than typed in.
//
// Corner c of a cube sits at offset (c & 1, (c >> 1) & 1, (c >> 2) & 1). Edges 0–3 run along x,
// 4–7 along y, 8–11 along z (see kEdgeCorners). A corner is "inside" when its value >= level.
#include <array>
#include <cstdint>

#include "isolab/geom/Math.h"

namespace isolab::volume::detail {

inline constexpr std::array<std::array<int, 2>, 12> kEdgeCorners{{
    {0, 1}, {2, 3}, {4, 5}, {6, 7},   // x edges
    {0, 2}, {1, 3}, {4, 6}, {5, 7},   // y edges
    {0, 4}, {1, 5}, {2, 6}, {3, 7},   // z edges
}};

/// Corner @p c's position in the unit cube.
geom::Vec3d cornerPosition(int c);
/// The edge joining corners @p a and @p b (a contract violation when they are not adjacent).
int edgeBetween(int a, int b);
geom::Vec3d edgeMidpoint(int e);
/// True when edges a and b lie on a common cube face (a chord between them would lie in the face,
/// where the neighbouring cube could use it too).
bool shareFace(int a, int b);

/// How a face whose diagonal corners agree (the ambiguous case) is cut.
enum class FaceRule {
    JoinInside,      ///< the two inside corners are connected across the face
    SeparateInside,  ///< each inside corner is cut off on its own
};

struct CaseEntry {
    uint8_t triangleCount = 0;
    std::array<std::array<int8_t, 3>, 12> triangles{};  ///< edge indices, counter-clockwise seen from outside
};

/// The 256 cases for a face rule. Every cube's surface patch is bounded by segments on its faces
/// that depend only on that face's four corners, so neighbouring cubes always agree: the result is
/// watertight, manifold and consistently oriented wherever the surface is closed.
const std::array<CaseEntry, 256>& caseTable(FaceRule rule = FaceRule::JoinInside);

}  // namespace isolab::volume::detail
