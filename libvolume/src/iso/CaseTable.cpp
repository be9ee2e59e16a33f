// Derivation of the marching-cubes case table (Lorensen & Cline 1987, course notes 8.3.2).
//
// Instead of a hand-typed 256-entry table (whose ambiguous faces are a classic source of holes),
// each case is built from the cube's faces: on every face the edges whose ends differ are joined
// by segments (one segment for two cut edges; for four, the pairing given by the face rule), each
// segment directed so the surface normal points from inside to outside. The segments form closed
// loops; each loop is fan-triangulated.
#include "iso/CaseTable.h"

#include <cstdlib>
#include <vector>

#include "isolab/geom/Math.h"
#include "isolab/geom/Result.h"

namespace isolab::volume::detail {

using geom::Vec3d;

Vec3d cornerPosition(int c) { return {double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; }

int edgeBetween(int a, int b) {
    for (int e = 0; e < 12; ++e) {
        const auto& ec = kEdgeCorners[static_cast<std::size_t>(e)];
        if ((ec[0] == a && ec[1] == b) || (ec[0] == b && ec[1] == a)) return e;
    }
    ISOLAB_CHECK(false);
    return -1;
}

Vec3d edgeMidpoint(int e) {
    const auto& ec = kEdgeCorners[static_cast<std::size_t>(e)];
    return (cornerPosition(ec[0]) + cornerPosition(ec[1])) * 0.5;
}

bool shareFace(int a, int b) {
    const auto& ea = kEdgeCorners[static_cast<std::size_t>(a)];
    const auto& eb = kEdgeCorners[static_cast<std::size_t>(b)];
    // A face is a fixed value of one coordinate bit; an edge lies on the faces of the two bits its
    // corners share.
    for (int axis = 0; axis < 3; ++axis) {
        const int bit = 1 << axis;
        const bool aFixed = (ea[0] & bit) == (ea[1] & bit), bFixed = (eb[0] & bit) == (eb[1] & bit);
        if (aFixed && bFixed && (ea[0] & bit) == (eb[0] & bit)) return true;
    }
    return false;
}

namespace {

struct Face {
    std::array<int, 4> corners;  // cyclic order
    Vec3d outwardNormal;
};

std::array<Face, 6> makeFaces() {
    std::array<Face, 6> faces{};
    int f = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const int b = (axis + 1) % 3, c = (axis + 2) % 3;
        for (int side = 0; side < 2; ++side) {
            auto corner = [&](int vb, int vc) { return (side << axis) | (vb << b) | (vc << c); };
            Face face;
            face.corners = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
            face.outwardNormal = Vec3d{};
            face.outwardNormal[axis] = side == 0 ? -1.0 : 1.0;
            faces[static_cast<std::size_t>(f++)] = face;
        }
    }
    return faces;
}

/// Directs segment a→b so that the surface normal points away from the inside: with reference
/// corner r on the face, N·((b−a) × (r − mid)) is negative for an inside r, positive for outside.
void orient(int& a, int& b, int referenceCorner, bool referenceInside, const Vec3d& faceNormal) {
    const Vec3d pa = edgeMidpoint(a), pb = edgeMidpoint(b);
    const Vec3d m = cornerPosition(referenceCorner) - (pa + pb) * 0.5;
    const double s = geom::dot(faceNormal, geom::cross(pb - pa, m));
    ISOLAB_CHECK(s != 0);
    if ((s < 0) != referenceInside) std::swap(a, b);
}

CaseEntry buildCase(int mask, FaceRule rule, const std::array<Face, 6>& faces) {
    auto inside = [mask](int c) { return ((mask >> c) & 1) != 0; };
    std::array<int, 12> next;
    next.fill(-1);
    for (const Face& face : faces) {
        const auto& q = face.corners;
        std::array<int, 4> edges{};
        int cuts = 0;
        for (int s = 0; s < 4; ++s) {
            edges[static_cast<std::size_t>(s)] = edgeBetween(q[static_cast<std::size_t>(s)], q[static_cast<std::size_t>((s + 1) % 4)]);
            cuts += inside(q[static_cast<std::size_t>(s)]) != inside(q[static_cast<std::size_t>((s + 1) % 4)]) ? 1 : 0;
        }
        auto addSegment = [&](int ea, int eb, int referenceCorner) {
            orient(ea, eb, referenceCorner, inside(referenceCorner), face.outwardNormal);
            ISOLAB_CHECK(next[static_cast<std::size_t>(ea)] == -1);
            next[static_cast<std::size_t>(ea)] = eb;
        };
        if (cuts == 2) {
            std::array<int, 2> cut{};
            std::array<int, 2> side{};
            int n = 0;
            for (int s = 0; s < 4; ++s)
                if (inside(q[static_cast<std::size_t>(s)]) != inside(q[static_cast<std::size_t>((s + 1) % 4)])) {
                    side[static_cast<std::size_t>(n)] = s;
                    cut[static_cast<std::size_t>(n++)] = edges[static_cast<std::size_t>(s)];
                }
            // Reference: the corner after the first cut edge lies on one side of the segment.
            const int reference = q[static_cast<std::size_t>((side[0] + 1) % 4)];
            addSegment(cut[0], cut[1], reference);
        } else if (cuts == 4) {
            // Diagonal corners agree. Cut off the two corners of the class that is not joined.
            const bool firstInside = inside(q[0]);
            // Corners 0 and 2 share a class; 1 and 3 share the other.
            const bool joinZeroTwo = (rule == FaceRule::JoinInside) == firstInside;
            const int isolatedA = joinZeroTwo ? 1 : 0, isolatedB = joinZeroTwo ? 3 : 2;
            for (int iso : {isolatedA, isolatedB}) {
                const int before = edges[static_cast<std::size_t>((iso + 3) % 4)];  // edge from corner iso-1 to iso
                const int after = edges[static_cast<std::size_t>(iso)];             // edge from corner iso to iso+1
                addSegment(before, after, q[static_cast<std::size_t>(iso)]);
            }
        } else {
            ISOLAB_CHECK(cuts == 0);
        }
    }
    CaseEntry entry;
    std::array<bool, 12> visited{};
    for (int start = 0; start < 12; ++start) {
        if (next[static_cast<std::size_t>(start)] == -1 || visited[static_cast<std::size_t>(start)]) continue;
        std::vector<int> loop;
        for (int e = start; !visited[static_cast<std::size_t>(e)]; e = next[static_cast<std::size_t>(e)]) {
            visited[static_cast<std::size_t>(e)] = true;
            loop.push_back(e);
            ISOLAB_CHECK(next[static_cast<std::size_t>(e)] != -1);
        }
        ISOLAB_CHECK(loop.size() >= 3);
        // Fan from a root whose diagonals never join two vertices on one cube face: such a chord
        // would lie in the face, where the neighbouring cube may use it too (a non-manifold edge).
        const std::size_t n = loop.size();
        std::size_t root = n;
        for (std::size_t r = 0; r < n && root == n; ++r) {
            bool ok = true;
            for (std::size_t d = 2; d + 1 < n && ok; ++d) ok = !shareFace(loop[r], loop[(r + d) % n]);
            if (ok) root = r;
        }
        ISOLAB_CHECK(root < n);
        for (std::size_t i = 1; i + 1 < n; ++i) {
            ISOLAB_CHECK(entry.triangleCount < entry.triangles.size());
            entry.triangles[entry.triangleCount++] = {static_cast<int8_t>(loop[root]), static_cast<int8_t>(loop[(root + i) % n]),
                                                      static_cast<int8_t>(loop[(root + i + 1) % n])};
        }
    }
    return entry;
}

std::array<CaseEntry, 256> buildTable(FaceRule rule) {
    const auto faces = makeFaces();
    std::array<CaseEntry, 256> table{};
    for (int mask = 0; mask < 256; ++mask) table[static_cast<std::size_t>(mask)] = buildCase(mask, rule, faces);
    return table;
}

}  // namespace

const std::array<CaseEntry, 256>& caseTable(FaceRule rule) {
    static const std::array<CaseEntry, 256> join = buildTable(FaceRule::JoinInside);
    static const std::array<CaseEntry, 256> separate = buildTable(FaceRule::SeparateInside);
    return rule == FaceRule::JoinInside ? join : separate;
}

}  // namespace isolab::volume::detail
