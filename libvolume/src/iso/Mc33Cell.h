#pragma once
// Internal: one MC33 cell's polygons and interior vertex, decided and placed once for every path
// that walks cells (the dense engine's cellRow and emitExtraVertex in FlyingEdges33.cpp, the sparse
// path's blocks), so that their triangles and interior vertices are the same.
#include "iso/Mc33Topology.h"
#include "isolab/geom/Math.h"

namespace isolab::volume::detail {

/// The polygons of a cell of corner mask @p mask (not 0 or 255): the table's when the mask needs
/// no values, else decided by its face and interior tests on the corner values (value(c) for
/// corner c, as a double), with @p ambiguous set.
template <class CornerValue>
const Mc33Polygons& mc33CellPolygons(const Mc33Table& table, int mask, double level, const CornerValue& value, Mc33Polygons& scratch,
                                     Mc33Counters& counters, bool& ambiguous) {
    ambiguous = !table.isSimple(mask);
    if (!ambiguous) return table.config(mask, 0).discs;
    std::array<double, 8> values{}, f{};
    for (int c = 0; c < 8; ++c) values[static_cast<std::size_t>(c)] = value(c);
    mc33Relative(values, level, f);
    return mc33Polygonise(table.config(mask, mc33FaceBits(mask, f)), f, scratch, counters);
}

/// An interior vertex: the mean of the extra's edge vertices, or halfway between its anchor edge's vertex and that
/// mean (a tube ring vertex, with the anchor's normal);
/// edgeVertex(e, position, normal) gives the vertex on cell edge e.
template <class EdgeVertex>
void mc33ExtraVertex(const Mc33Extra& extra, const EdgeVertex& edgeVertex, geom::Vec3d& position, geom::Vec3d& normal) {
    geom::Vec3d mean, meanNormal, p, n, anchorP, anchorN;
    int count = 0;
    for (int e = 0; e < 12; ++e) {
        const bool inMean = (extra.meanEdges >> e) & 1u;
        if (!inMean && e != extra.anchorEdge) continue;
        edgeVertex(e, p, n);
        if (e == extra.anchorEdge) anchorP = p, anchorN = n;
        if (inMean) {
            mean = mean + p;
            meanNormal = meanNormal + n;
            ++count;
        }
    }
    mean = mean / double(count);
    if (extra.anchorEdge >= 0) {
        position = (anchorP + mean) * 0.5;
        normal = anchorN;
    } else {
        position = mean;
        normal = geom::normalized(meanNormal);
    }
}

}  // namespace isolab::volume::detail
