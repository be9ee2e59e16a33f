#pragma once
/// @file Accuracy.h
/// @brief The figures of docs/accuracy.md: isolab's isosurfaces of the data-synth phantoms (sphere,
/// torus, ellipsoid; isotropic, anisotropic and gantry-tilted grids; MC33 and the reference
/// marching cubes) measured against the shapes' analytic volume, area, topology and surface.
///
/// isolab-accuracy writes the document (scripts/accuracy); test_accuracy checks every figure
/// against the analytic truth within the bounds of Row and that the document is up to date.

#include <cstddef>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/MarchingCubes.h"

namespace isolab::accuracy {

/// Vertices must lie within this share of the longest voxel edge of the analytic surface.
inline constexpr double kSurfaceVoxels = 0.1;

/// One phantom on one grid, extracted by one method.
struct Case {
    std::string id;        ///< "sphere 1x1x2.5 tilt mc33": unique, the row's key in the document
    std::string shape;     ///< "sphere", "torus", "ellipsoid"
    std::string grid;      ///< "1 mm", "1 x 1 x 2.5 mm", "1 x 1 x 2.5 mm, tilt 20 deg"
    volume::IsoMethod method = volume::IsoMethod::MC33;
    synth::PhantomOptions options;  ///< shape parameters set explicitly
};

/// The analytic truth of a case, from the formulas (not from data-synth's truth file).
struct Truth {
    double volumeMm3 = 0;
    double areaMm2 = 0;
    int genus = 0;
};

struct Row {
    Case c;
    Truth truth;
    std::size_t triangles = 0, vertices = 0, components = 0;
    double volumeMm3 = 0, areaMm2 = 0;
    long long euler = 0;
    int genus = 0;              ///< (2·components − χ) / 2, meaningful when watertight
    bool watertight = false, manifold = false;
    double maxDistanceMm = 0;   ///< largest vertex distance to the analytic surface
    double longestEdgeMm = 0;   ///< longest voxel step of the grid (row, column, slice step along the table)
    double cellDiagonalMm = 0;  ///< longest diagonal of a voxel cell (sheared by a tilt)
    double curvatureRadiusMm = 0;  ///< smallest radius of curvature of the analytic surface

    double volumeError() const { return volumeMm3 / truth.volumeMm3 - 1; }
    double areaError() const { return areaMm2 / truth.areaMm2 - 1; }
    /// The chordal bounds (docs/accuracy.md, "Bounds"), from the grid and the shape alone: a
    /// triangle whose edges are no longer than the cell diagonal D, corners on a surface of
    /// smallest radius of curvature rho, lies within the sagitta s = D^2 / (8 rho) of it. The
    /// volume can be off by at most area * s, relative (A/V) s; the area by 2 s / rho relative
    /// (exact for a sphere shrunk by s).
    double volumeBound() const { return truth.areaMm2 / truth.volumeMm3 * sagittaMm(); }
    double areaBound() const { return 2 * sagittaMm() / curvatureRadiusMm; }
    double distanceBoundMm() const { return kSurfaceVoxels * longestEdgeMm; }
    double sagittaMm() const { return cellDiagonalMm * cellDiagonalMm / (8 * curvatureRadiusMm); }
    /// Every figure within its bound and the topology of the shape (closed, manifold, one
    /// component, genus as the truth).
    bool withinBounds() const;
};

/// The cases of the document, in its order.
std::vector<Case> cases();

Truth analyticTruth(const Case& c);

/// Synthesises the phantom, extracts its isosurface at the phantom's level and measures it.
Result<Row> measure(const Case& c);

/// The whole document (Markdown), stable for the same rows.
std::string markdown(const std::vector<Row>& rows);

/// A row as the document states it (the table's columns, parsed back).
struct StatedRow {
    std::string id;
    std::size_t triangles = 0, vertices = 0;
    double volumeErrorPercent = 0, areaErrorPercent = 0, distanceMm = 0;
    long long euler = 0;
    int genus = 0;
    bool watertight = false, manifold = false;
};

/// The rows of the document's table (lines starting "| `id` |").
std::vector<StatedRow> parseTable(const std::string& markdown);

}  // namespace isolab::accuracy
