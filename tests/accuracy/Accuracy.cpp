#include "Accuracy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/synth/Shapes.h"

namespace isolab::accuracy {

namespace {

using geom::kPi;
using geom::Vec3d;

// Shapes: one size each, off the grid centre by a fraction of a voxel so that no symmetry of the
// grid helps the extraction.
constexpr double kSphereRadius = 20;
constexpr double kTorusMajor = 18, kTorusMinor = 7;
const std::array<double, 3> kEllipsoidRadii{26, 20, 14};
const Vec3d kShapeCentre{0.3, -0.2, 0.1};

struct Grid {
    const char* label;
    const char* key;
    volume::Dims dims;
    std::array<double, 3> spacing;
    double tiltDegrees;
};
const Grid kGrids[] = {
    {"1 mm", "1mm", {64, 64, 64}, {1, 1, 1}, 0},
    {"1 x 1 x 2.5 mm", "1x1x2.5", {64, 64, 26}, {1, 1, 2.5}, 0},
    {"1 x 1 x 2.5 mm, tilt 20 deg", "1x1x2.5-tilt20", {64, 64, 26}, {1, 1, 2.5}, 20},
};

std::string fixed(double v, int decimals) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return b;
}
std::string percent(double fraction) {
    char b[64];
    std::snprintf(b, sizeof b, "%+.3f %%", 100 * fraction);
    return b;
}
const char* yesNo(bool b) { return b ? "yes" : "no"; }
const char* methodName(volume::IsoMethod m) { return m == volume::IsoMethod::MC33 ? "MC33" : "mc"; }

/// Distance of p to the analytic surface, mm: exact for the sphere and the torus (axis z); for the
/// ellipsoid the first-order |F| / |grad F| of F = (x/a)² + (y/b)² + (z/c)² − 1, exact on the
/// surface and within O(d²) of the distance d near it.
double surfaceDistance(const std::string& shape, const Vec3d& p) {
    const Vec3d q = p - kShapeCentre;
    if (shape == "sphere") return std::abs(geom::norm(q) - kSphereRadius);
    if (shape == "torus") return std::abs(std::hypot(std::hypot(q.x, q.y) - kTorusMajor, q.z) - kTorusMinor);
    const double a = kEllipsoidRadii[0], b = kEllipsoidRadii[1], c = kEllipsoidRadii[2];
    const double f = q.x * q.x / (a * a) + q.y * q.y / (b * b) + q.z * q.z / (c * c) - 1;
    const double gradient = 2 * std::sqrt(q.x * q.x / (a * a * a * a) + q.y * q.y / (b * b * b * b) + q.z * q.z / (c * c * c * c));
    return std::abs(f) / gradient;
}

}  // namespace

bool Row::withinBounds() const {
    return std::abs(volumeError()) <= volumeBound() && std::abs(areaError()) <= areaBound() && maxDistanceMm <= distanceBoundMm() &&
           watertight && manifold && components == 1 && genus == truth.genus;
}

std::vector<Case> cases() {
    std::vector<Case> all;
    for (const char* shape : {"sphere", "torus", "ellipsoid"})
        for (const Grid& grid : kGrids)
            for (const auto method : {volume::IsoMethod::MC33, volume::IsoMethod::MarchingCubes}) {
                Case c;
                c.shape = shape;
                c.grid = grid.label;
                c.method = method;
                c.id = std::string(shape) + " " + grid.key + " " + (method == volume::IsoMethod::MC33 ? "mc33" : "mc");
                c.options = synth::defaultOptions(shape);
                c.options.dims = grid.dims;
                c.options.spacingMm = grid.spacing;
                c.options.tiltDegrees = grid.tiltDegrees;
                c.options.shapeCentreMm = kShapeCentre;
                if (c.shape == "sphere") c.options.radiusMm = kSphereRadius;
                if (c.shape == "torus") c.options.majorRadiusMm = kTorusMajor, c.options.minorRadiusMm = kTorusMinor;
                if (c.shape == "ellipsoid") c.options.radiiMm = kEllipsoidRadii;
                all.push_back(c);
            }
    return all;
}

Truth analyticTruth(const Case& c) {
    if (c.shape == "sphere") return {4.0 / 3.0 * kPi * std::pow(kSphereRadius, 3), 4 * kPi * kSphereRadius * kSphereRadius, 0};
    if (c.shape == "torus") return {2 * kPi * kPi * kTorusMajor * kTorusMinor * kTorusMinor, 4 * kPi * kPi * kTorusMajor * kTorusMinor, 1};
    const double a = kEllipsoidRadii[0], b = kEllipsoidRadii[1], c3 = kEllipsoidRadii[2];
    // Area: Legendre's closed form with incomplete elliptic integrals of the first and second kind.
    return {4.0 / 3.0 * kPi * a * b * c3, synth::ellipsoidAreaLegendreMm2(a, b, c3), 0};
}

Result<Row> measure(const Case& c) {
    auto phantom = synth::makePhantom(c.shape, c.options);
    if (!phantom) return Result<Row>::failureFrom(phantom);
    if (!phantom->truth.notes.empty())
        return Result<Row>::failure(c.id + ": the phantom does not fit its grid: " + phantom->truth.notes.front());
    volume::IsoOptions iso;
    iso.level = phantom->suggestedLevel;
    iso.method = c.method;
    auto mesh = volume::extractIsosurface(phantom->volume, iso);
    if (!mesh) return Result<Row>::failureFrom(mesh);
    Row row;
    row.c = c;
    row.truth = analyticTruth(c);
    row.triangles = mesh->triangleCount();
    row.vertices = mesh->vertexCount();
    row.volumeMm3 = geom::enclosedVolumeMm3(*mesh);
    row.areaMm2 = geom::surfaceAreaMm2(*mesh);
    const auto topology = geom::analyseTopology(*mesh);
    row.euler = topology.eulerCharacteristic;
    row.components = topology.components;
    row.genus = static_cast<int>((2 * static_cast<long long>(topology.components) - topology.eulerCharacteristic) / 2);
    row.watertight = topology.watertight();
    row.manifold = topology.manifold();
    for (const auto& p : mesh->positions) row.maxDistanceMm = std::max(row.maxDistanceMm, surfaceDistance(c.shape, {p[0], p[1], p[2]}));
    const auto& geometry = phantom->volume.geometry;
    const auto& spacing = geometry.spacingMm;  // the slice step along the table for a tilted grid
    row.longestEdgeMm = *std::max_element(spacing.begin(), spacing.end());
    const Vec3d di = geometry.direction.column(0) * spacing[0], dj = geometry.direction.column(1) * spacing[1],
                dk = geometry.direction.column(2) * spacing[2];
    for (const Vec3d& diagonal : {di + dj + dk, di + dj - dk, di - dj + dk, di - dj - dk})
        row.cellDiagonalMm = std::max(row.cellDiagonalMm, geom::norm(diagonal));
    // Smallest radius of curvature: the sphere's radius; the torus's tube (its principal radii are
    // r and (R + r cos v) / cos v, never smaller than r in magnitude); the ellipsoid's c^2 / a at
    // the ends of its longest axis (a >= b >= c).
    const double a = kEllipsoidRadii[0], c3 = kEllipsoidRadii[2];
    row.curvatureRadiusMm = c.shape == "sphere" ? kSphereRadius : c.shape == "torus" ? kTorusMinor : c3 * c3 / a;
    return row;
}

std::string markdown(const std::vector<Row>& rows) {
    std::ostringstream s;
    s << "# Isosurface accuracy on phantoms with analytic truth\n\n"
         "<!-- Generated by scripts/accuracy (build/release/bin/isolab-accuracy, tests/accuracy/): do not edit by hand. -->\n\n"
         "Isolab's isosurfaces of the data-synth phantoms, measured against the shapes' analytic figures.\n"
         "Regenerate this page with `scripts/accuracy` (it builds `isolab-accuracy` and runs\n"
         "`build/release/bin/isolab-accuracy -o docs/accuracy.md`); `ctest -R accuracy` fails when a figure\n"
         "leaves the bounds below or when this page is out of date.\n\n"
         "## Method\n\n"
         "- Phantoms: `isolab-synth`'s sphere (radius " << fixed(kSphereRadius, 0) << " mm), torus (R " << fixed(kTorusMajor, 0) << " mm, r "
      << fixed(kTorusMinor, 0) << " mm, axis z) and ellipsoid (semi-axes " << fixed(kEllipsoidRadii[0], 0) << ", " << fixed(kEllipsoidRadii[1], 0)
      << ", " << fixed(kEllipsoidRadii[2], 0) << " mm), centred at LPS (0.3, -0.2, 0.1) mm, a fraction of a voxel off the grid centre,\n"
         "  int16, inside 1000, outside 0, with data-synth's linear edge ramp (Phantom.h); level 500.\n"
         "- Grids: 64 x 64 x 64 voxels of 1 mm; 64 x 64 x 26 of 1 x 1 x 2.5 mm; the same with 20 degrees of gantry tilt\n"
         "  (sheared slices: the slice step along the table is 2.5 / cos 20 = 2.66 mm).\n"
         "- Extraction: `extractIsosurface` with MC33 (the default of `isolab-cli iso`) and with the reference\n"
         "  Lorensen & Cline marching cubes (`--method mc`), in process, the code `isolab-cli iso` runs.\n"
         "- Truth from the formulas: sphere volume 4/3 pi r^3, area 4 pi r^2, genus 0; torus volume 2 pi^2 R r^2,\n"
         "  area 4 pi^2 R r, genus 1; ellipsoid volume 4/3 pi abc, area by Legendre's closed form (incomplete elliptic\n"
         "  integrals), genus 0.\n"
         "- Measured: enclosed volume (divergence theorem) and area of the mesh; Euler characteristic chi = V - E + F;\n"
         "  genus (2 components - chi) / 2; watertight (every edge in two consistently oriented triangles) and manifold\n"
         "  (edges and vertex fans) from libgeom's `analyseTopology`; the largest distance of a vertex to the analytic\n"
         "  surface (exact for sphere and torus; first-order |F| / |grad F| for the ellipsoid).\n\n";

    s << "## Headline\n\n| shape | method | worst volume error | worst area error | worst vertex distance | topology |\n|---|---|---|---|---|---|\n";
    for (const char* shape : {"sphere", "torus", "ellipsoid"})
        for (const char* method : {"MC33", "mc"}) {
            double volume = 0, area = 0, distance = 0;
            bool topologyOk = true;
            for (const auto& r : rows) {
                if (r.c.shape != shape || methodName(r.c.method) != std::string(method)) continue;
                if (std::abs(r.volumeError()) > std::abs(volume)) volume = r.volumeError();
                if (std::abs(r.areaError()) > std::abs(area)) area = r.areaError();
                distance = std::max(distance, r.maxDistanceMm);
                topologyOk = topologyOk && r.watertight && r.manifold && r.components == 1 && r.genus == r.truth.genus;
            }
            s << "| " << shape << " | " << method << " | " << percent(volume) << " | " << percent(area) << " | " << fixed(distance, 3)
              << " mm | " << (topologyOk ? "watertight, manifold, genus as the truth on every grid" : "NOT as the truth") << " |\n";
        }

    s << "\n## Bounds\n\n"
         "`test_accuracy` requires of every row a watertight, manifold surface of one component with the shape's genus, and\n"
         "errors within bounds that follow from the grid and the shape alone, not from measurements:\n\n"
         "- Chordal bound. A triangle whose edges are no longer than the longest diagonal D of a voxel cell (sheared by a\n"
         "  tilt), with its corners on a surface whose smallest radius of curvature is rho, lies within the sagitta\n"
         "  s = D^2 / (8 rho) of the surface. The enclosed volume can then be off by at most area x s, relative\n"
         "  (A / V) s, and the area by 2 s / rho relative (exact for a sphere shrunk by s). rho: the sphere's radius, the\n"
         "  torus's tube radius r, the ellipsoid's c^2 / a (smallest semi-axis squared over the largest).\n"
         "- Vertices: within " << fixed(kSurfaceVoxels, 2) << " of the longest voxel edge of the analytic surface (linear interpolation\n"
         "  of data-synth's ramp, which is linear in the signed distance, is off only by the curvature of the distance\n"
         "  along a cell edge).\n\n"
         "It also checks that each row below is what the code measures now (counts exactly; figures to the digits\n"
         "printed). MC33 and the reference marching cubes give the same surfaces here: the phantoms' smooth ramps\n"
         "have no ambiguous cell faces, where the two differ (tests/libvolume/Mc33Test.cpp covers those).\n\n";

    s << "## All cases\n\n"
         "| case | shape | grid | method | triangles | vertices | volume mm^3 (truth) | volume error (bound) | area mm^2 (truth) | area error (bound) "
         "| chi | genus (truth) | watertight | manifold | max vertex distance mm (bound) |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows)
        s << "| `" << r.c.id << "` | " << r.c.shape << " | " << r.c.grid << " | " << methodName(r.c.method) << " | " << r.triangles << " | "
          << r.vertices << " | " << fixed(r.volumeMm3, 1) << " (" << fixed(r.truth.volumeMm3, 1) << ") | " << percent(r.volumeError()) << " (" << fixed(100 * r.volumeBound(), 3) << " %) | "
          << fixed(r.areaMm2, 1) << " (" << fixed(r.truth.areaMm2, 1) << ") | " << percent(r.areaError()) << " (" << fixed(100 * r.areaBound(), 3) << " %) | " << r.euler << " | " << r.genus
          << " (" << r.truth.genus << ") | " << yesNo(r.watertight) << " | " << yesNo(r.manifold) << " | " << fixed(r.maxDistanceMm, 3) << " (" << fixed(r.distanceBoundMm(), 3) << ") |\n";
    return s.str();
}

std::vector<StatedRow> parseTable(const std::string& text) {
    std::vector<StatedRow> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| `", 0) != 0) continue;
        std::vector<std::string> cells;
        std::istringstream cellStream(line.substr(1));
        for (std::string cell; std::getline(cellStream, cell, '|');) {
            const auto first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
            cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
        }
        if (cells.size() < 15) continue;
        StatedRow r;
        r.id = cells[0].substr(1, cells[0].size() - 2);
        r.triangles = std::stoul(cells[4]);
        r.vertices = std::stoul(cells[5]);
        r.volumeErrorPercent = std::stod(cells[7]);
        r.areaErrorPercent = std::stod(cells[9]);
        r.euler = std::stoll(cells[10]);
        r.genus = std::stoi(cells[11]);
        r.watertight = cells[12] == "yes";
        r.manifold = cells[13] == "yes";
        r.distanceMm = std::stod(cells[14]);
        rows.push_back(r);
    }
    return rows;
}

}  // namespace isolab::accuracy
