#pragma once
// Internal: cell topology of Marching Cubes 33 (Chernyaev 1995, with the corrections of Custodio et
// al. 2013), derived from the trilinear interpolant instead of typed in.
//
// Within one cube the isosurface of the trilinear interpolant is a set of discs and tubes (the
// interpolant is harmonic, so no closed component lies inside a cell). Its trace on the cube's
// faces is fixed by the bilinear face interpolants: on a face whose diagonal corners agree, the
// asymptotic decider (Nielson & Hamann 1991) tells whether the inside corners are joined. These
// traces form closed loops on the cube's boundary; each (mask, face decisions) configuration is
// tabulated once with its loops, the corner patches they bound and an all-discs triangulation.
// Whether two loops are instead joined by a tube (MC33's interior ambiguity: cases 4.1.2, 6.1.2,
// 7.4.2, 10.1.2, 12.1.2, 13.5.2 and their complements) is decided per cell by tracing the
// connectivity of the interpolant's inside (and outside) region through the cube slice by slice:
// each z-slice is bilinear, so its components are labelled by the square corners they contain and
// only change where a corner value or the slice's saddle value crosses the level (the sweep looks
// at each such event slice and between them; ties are decided as at level − ε, see
// mc33InteriorComponents). This is the role of Chernyaev's interior test, without its
// case-specific formulas (the source of the errors Custodio et al. list). Lewiner et al. 2003
// describe the tabulate-then-test implementation.
//
// Corner c of a cube sits at (c & 1, (c >> 1) & 1, (c >> 2) & 1); edges as in CaseTable.h.
// Vertex references in triangles: 0..11 the vertex on that cube edge, 12 + s extra vertex s.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "iso/CaseTable.h"

namespace isolab::volume::detail {

inline constexpr int kMc33ExtraBase = 12;
inline constexpr int kMc33MaxTriangles = 48;
inline constexpr int kMc33MaxExtras = 24;
inline constexpr int kMc33MaxLoops = 6;

/// An interior vertex: the mean of the vertices on the edges in meanEdges; when anchorEdge >= 0,
/// halfway between that edge's vertex and the mean (the rings of a tube).
struct Mc33Extra {
    uint16_t meanEdges = 0;
    int8_t anchorEdge = -1;
};

/// Triangles (counter-clockwise seen from outside, outside = below the level) and interior
/// vertices of one cell.
struct Mc33Polygons {
    uint8_t triangleCount = 0;
    uint8_t extraCount = 0;
    std::array<std::array<int8_t, 3>, kMc33MaxTriangles> triangles{};
    std::array<Mc33Extra, kMc33MaxExtras> extras{};
};

struct Mc33Loop {
    uint8_t start = 0, size = 0;              ///< range in Mc33Config::loopEdges
    uint8_t insidePatch = 0, outsidePatch = 0;  ///< the boundary patches on either side
};

/// One tabulated configuration: a corner mask with one decision per ambiguous face.
struct Mc33Config {
    uint8_t loopCount = 0;
    std::array<int8_t, 12> loopEdges{};  ///< loops one after the other, each in boundary order
    std::array<Mc33Loop, kMc33MaxLoops> loops{};
    std::array<uint8_t, 8> cornerPatch{};  ///< the boundary patch (inside or outside) of each corner
    bool mayTube = false;                  ///< some loop pair could be joined by a tube: run the interior test
    Mc33Polygons discs;                    ///< every loop capped by a disc
};

/// An ambiguous face of a mask: corners in cyclic order, q[0], q[2] inside.
struct Mc33AmbiguousFace {
    std::array<uint8_t, 4> q{};
};

/// A corner value relative to the level, as every MC33 face and interior test sees it. Ties are
/// resolved as the limit of the surface at level − ε, ε → 0+ (a sample equal to the level lies an
/// infinitesimal amount inside): the value is kept exact, and each test below decides its own
/// exact zeros by that limit, so no finite nudge competes with genuine small values.
inline double mc33RelativeValue(double value, double level) { return value - level; }

/// MC33's face rule, the asymptotic decider (Nielson & Hamann 1991) on relative values: on a face
/// whose diagonal corners agree, the inside corners (fa, fc ≥ 0) are joined through the face when
/// the bilinear saddle is inside, i.e. fa·fc >= fb·fd for the outside corners (fb, fd < 0). A tie
/// joins: at level − ε the products differ by ε(fa + fc − fb − fd) > 0. An inside corner at the
/// level (0) separates, as in the limit; a NaN corner (outside) separates. Marching squares uses it
/// so slice contours match the surface.
inline bool mc33FaceJoined(double fa, double fc, double fb, double fd) { return fa * fc >= fb * fd; }

class Mc33Table {
public:
    Mc33Table();

    /// Faces of the mask whose diagonal corners agree, in face order; their decisions index config().
    const std::vector<Mc33AmbiguousFace>& ambiguousFaces(int mask) const { return m_ambiguous[static_cast<std::size_t>(mask)]; }
    /// faceBits: bit b set when the inside corners of ambiguousFaces(mask)[b] are joined.
    const Mc33Config& config(int mask, unsigned faceBits) const {
        return m_configs[m_first[static_cast<std::size_t>(mask)] + faceBits];
    }
    /// True when the mask's only configuration needs no values (no ambiguous face, no interior test).
    bool isSimple(int mask) const { return m_simple[static_cast<std::size_t>(mask)]; }

private:
    std::array<std::vector<Mc33AmbiguousFace>, 256> m_ambiguous;
    std::array<std::size_t, 256> m_first{};
    std::array<bool, 256> m_simple{};
    std::vector<Mc33Config> m_configs;
};

const Mc33Table& mc33Table();

/// Corner values relative to the level (mc33RelativeValue): exact, zeros kept.
void mc33Relative(const std::array<double, 8>& values, double level, std::array<double, 8>& f);

/// Face decisions of a cell (bit per ambiguous face) by the asymptotic decider: the inside corners
/// are joined when the product of their values is at least that of the outside corners (the face's
/// saddle value is then at or above the level). Depends only on the face's four values, so the two
/// cubes sharing a face always agree.
unsigned mc33FaceBits(int mask, const std::array<double, 8>& f);

/// Counts from the interior test, for diagnostics and benchmarks.
struct Mc33Counters {
    uint64_t interiorTests = 0;
    uint64_t tunnels = 0;
};

/// The cell's polygons: the configuration's discs, or, when the trilinear interpolant joins two
/// boundary patches through the cell's interior, a built set with tubes in `scratch`.
const Mc33Polygons& mc33Polygonise(const Mc33Config& config, const std::array<double, 8>& f, Mc33Polygons& scratch,
                                   Mc33Counters& counters);

/// Connectivity inside the cube of the inside region (the closed set {f >= 0}) and of the outside
/// one (the open set {f < 0}), as a label per corner (-1 for corners not in the set), by the slice
/// sweep described above. These two sets are the limits of {f > −ε} and {f < −ε} as ε → 0+ (a
/// compact semi-algebraic set has the components of its small open neighbourhoods), so a body
/// saddle or a corner exactly at the level is decided as at level − ε.
void mc33InteriorComponents(const std::array<double, 8>& f, std::array<int8_t, 8>& insideLabels, std::array<int8_t, 8>& outsideLabels);

}  // namespace isolab::volume::detail
