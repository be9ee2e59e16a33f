// Marching squares against analytic contours, the documented saddle pairings, image borders, NaN,
// and the 3-D engines on a plane through voxel centres (JoinInside = the reference marching cubes,
// AsymptoticDecider = MC33).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/MarchingSquares.h"

using namespace isolab;
using volume::Contours;
using volume::SaddleRule;
using Polyline = std::vector<std::array<double, 2>>;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<float> image(int w, int h, const std::function<double(double, double)>& f) {
    std::vector<float> v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) v[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = static_cast<float>(f(x, y));
    return v;
}

bool closed(const Polyline& line) { return line.size() > 2 && line.front() == line.back(); }

/// Shoelace area in pixel coordinates (x right, y down). Contours running counter-clockwise on
/// screen around an inside region (the documented orientation) give a negative value here.
double shoelace(const Polyline& line) {
    double a = 0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) a += line[i][0] * line[i + 1][1] - line[i + 1][0] * line[i][1];
    return 0.5 * a;
}

bool onBorder(const std::array<double, 2>& p, int w, int h) {
    return p[0] < 1e-9 || p[1] < 1e-9 || p[0] > w - 1 - 1e-9 || p[1] > h - 1 - 1e-9;
}

}  // namespace

TEST_CASE("marchingSquares: a circle's contour lies on the circle and encloses its area", "[libvolume][marching-squares]") {
    const double cx = 31.3, cy = 30.7, r = GENERATE(5.5, 20.0);
    CAPTURE(r);
    const int w = 64, h = 64;
    const auto values = image(w, h, [&](double x, double y) { return r - std::hypot(x - cx, y - cy); });
    for (auto rule : {SaddleRule::JoinInside, SaddleRule::AsymptoticDecider}) {
        const Contours c = volume::marchingSquares(values.data(), w, h, 0.0, rule);
        REQUIRE(c.polylines.size() == 1);
        const Polyline& line = c.polylines.front();
        CHECK(closed(line));
        double worst = 0;
        for (const auto& p : line) worst = std::max(worst, std::abs(std::hypot(p[0] - cx, p[1] - cy) - r));
        CHECK(worst < 0.02);  // linear interpolation of a distance field: O(h²/r)
        // Negative: counter-clockwise on screen with y down, inside on the left.
        CHECK(-shoelace(line) == Approx(kPi * r * r).epsilon(0.01));
    }
}

TEST_CASE("marchingSquares: a ring gives an outer contour and a hole wound the other way", "[libvolume][marching-squares]") {
    const auto values = image(50, 50, [](double x, double y) {
        const double d = std::hypot(x - 24.6, y - 25.2);
        return std::min(d - 8.0, 18.0 - d);  // inside between radii 8 and 18
    });
    const Contours c = volume::marchingSquares(values.data(), 50, 50, 0.0);
    REQUIRE(c.polylines.size() == 2);
    std::vector<double> areas{shoelace(c.polylines[0]), shoelace(c.polylines[1])};
    std::sort(areas.begin(), areas.end());
    CHECK(areas[0] == Approx(-kPi * 18 * 18).epsilon(0.01));  // outer: counter-clockwise on screen
    CHECK(areas[1] == Approx(kPi * 8 * 8).epsilon(0.01));     // hole: clockwise on screen
}

TEST_CASE("marchingSquares: saddles pair crossings as documented by each rule", "[libvolume][marching-squares]") {
    // Inside corners (0,0) and (1,1); outside (1,0) and (0,1). Pixel (x, y) = values[y * 2 + x].
    // Crossings: top edge (y = 0), right (x = 1), bottom (y = 1), left (x = 0).
    auto sideOf = [](const std::array<double, 2>& p) {
        if (p[1] == 0) return 'T';
        if (p[0] == 1) return 'R';
        if (p[1] == 1) return 'B';
        return 'L';
    };
    auto pairs = [&](const Contours& c) {
        std::set<std::string> s;
        for (const auto& line : c.polylines) {
            REQUIRE(line.size() == 2);
            s.insert(std::string{sideOf(line.front()), sideOf(line.back())});
        }
        return s;
    };
    SECTION("a strong saddle (saddle value 0.5 >= level): both rules join the inside corners") {
        const std::vector<float> v{1, 0, 0, 1};
        // Joined: the segments cut off the outside corners (1,0) and (0,1), inside on the left.
        const std::set<std::string> joined{"RT", "LB"};
        CHECK(pairs(volume::marchingSquares(v.data(), 2, 2, 0.5, SaddleRule::JoinInside)) == joined);
        CHECK(pairs(volume::marchingSquares(v.data(), 2, 2, 0.5, SaddleRule::AsymptoticDecider)) == joined);
    }
    SECTION("a weak saddle (saddle value 0.3 < level): the decider separates, JoinInside still joins") {
        const std::vector<float> v{0.6f, 0, 0, 0.6f};
        CHECK(pairs(volume::marchingSquares(v.data(), 2, 2, 0.5, SaddleRule::JoinInside)) == std::set<std::string>{"RT", "LB"});
        // Separated: the segments cut off the inside corners (0,0) and (1,1).
        CHECK(pairs(volume::marchingSquares(v.data(), 2, 2, 0.5, SaddleRule::AsymptoticDecider)) == std::set<std::string>{"LT", "RB"});
    }
}

TEST_CASE("marchingSquares: contours cut by the image border are open and end on it", "[libvolume][marching-squares]") {
    const auto values = image(30, 20, [](double x, double y) { return 10.0 - std::hypot(x - 29.0, y - 0.0); });
    const Contours c = volume::marchingSquares(values.data(), 30, 20, 0.0);
    REQUIRE(c.polylines.size() == 1);
    const Polyline& line = c.polylines.front();
    CHECK_FALSE(closed(line));
    CHECK(onBorder(line.front(), 30, 20));
    CHECK(onBorder(line.back(), 30, 20));
    for (std::size_t i = 1; i + 1 < line.size(); ++i) CHECK_FALSE(onBorder(line[i], 30, 20));
    // Inside on the left: it starts on the top border (y = 0) and ends on the right one (x = 29).
    CHECK(line.front()[1] == Approx(0));
    CHECK(line.back()[0] == Approx(29));
}

TEST_CASE("marchingSquares: NaN counts as outside", "[libvolume][marching-squares]") {
    auto values = image(20, 20, [](double, double) { return 1.0; });
    for (int y = 8; y < 12; ++y)
        for (int x = 5; x < 9; ++x) values[static_cast<std::size_t>(y * 20 + x)] = std::numeric_limits<float>::quiet_NaN();
    const Contours c = volume::marchingSquares(values.data(), 20, 20, 0.5);
    REQUIRE(c.polylines.size() == 1);
    CHECK(closed(c.polylines.front()));
    CHECK(shoelace(c.polylines.front()) > 0);  // a hole in the inside region
    for (const auto& p : c.polylines.front()) {
        CHECK(p[0] > 3.9);
        CHECK(p[0] < 9.1);
    }
    const Contours none = volume::marchingSquares(values.data(), 20, 20, std::numeric_limits<double>::quiet_NaN());
    CHECK(none.polylines.empty());
}

namespace {

using Segments = std::set<std::pair<uint32_t, uint32_t>>;

/// A saddle-rich field on an anisotropic grid (origin 0, identity direction), float32.
volume::Volume saddleField() {
    auto v = volume::Volume::allocate({24, 22, 7}, volume::ScalarType::Float32);
    REQUIRE(v);
    v->geometry.spacingMm = {0.8, 1.1, 2.0};
    const auto& d = v->dims();
    float* data = v->dataAs<float>();
    for (int64_t k = 0; k < d[2]; ++k)
        for (int64_t j = 0; j < d[1]; ++j)
            for (int64_t i = 0; i < d[0]; ++i)
                data[v->index(i, j, k)] = static_cast<float>(std::sin(0.9 * double(i)) * std::sin(0.8 * double(j)) + 0.2 * std::cos(0.7 * double(k)));
    return std::move(*v);
}

/// The surface's trace on the plane z = zPlane: mesh edges in the plane with triangles on both
/// sides (edges inside one cell's face triangulation have triangles on one side only).
Segments meshTrace(const geom::TriangleMesh& mesh, float zPlane) {
    std::map<std::pair<uint32_t, uint32_t>, std::array<int, 2>> sides;  // edge -> (triangles below, above)
    for (const auto& t : mesh.triangles)
        for (int e = 0; e < 3; ++e) {
            const uint32_t a = t[static_cast<std::size_t>(e)], b = t[static_cast<std::size_t>((e + 1) % 3)], o = t[static_cast<std::size_t>((e + 2) % 3)];
            if (mesh.positions[a][2] != zPlane || mesh.positions[b][2] != zPlane) continue;
            auto& s = sides[{std::min(a, b), std::max(a, b)}];
            if (mesh.positions[o][2] < zPlane) ++s[0];
            if (mesh.positions[o][2] > zPlane) ++s[1];
        }
    Segments segments;
    for (const auto& [edge, s] : sides)
        if (s[0] > 0 && s[1] > 0) segments.insert(edge);
    return segments;
}

/// Contour segments as pairs of mesh vertices on the plane, matched by position (mm).
Segments contourAsMeshEdges(const Contours& c, const geom::TriangleMesh& mesh, float zPlane, const std::array<double, 3>& spacing) {
    std::vector<uint32_t> planeVertices;
    for (uint32_t i = 0; i < mesh.positions.size(); ++i)
        if (mesh.positions[i][2] == zPlane) planeVertices.push_back(i);
    auto vertexAt = [&](const std::array<double, 2>& px) {
        const double x = px[0] * spacing[0], y = px[1] * spacing[1];
        for (uint32_t i : planeVertices)
            if (std::abs(mesh.positions[i][0] - x) < 1e-4 && std::abs(mesh.positions[i][1] - y) < 1e-4) return int64_t(i);
        return int64_t(-1);
    };
    Segments segments;
    for (const auto& line : c.polylines)
        for (std::size_t i = 0; i + 1 < line.size(); ++i) {
            const int64_t a = vertexAt(line[i]), b = vertexAt(line[i + 1]);
            REQUIRE(a >= 0);
            REQUIRE(b >= 0);
            segments.insert({uint32_t(std::min(a, b)), uint32_t(std::max(a, b))});
        }
    return segments;
}

}  // namespace

TEST_CASE("marchingSquares: JoinInside contours equal the reference marching cubes on a voxel plane", "[libvolume][marching-squares][iso]") {
    auto v = saddleField();
    const double level = 0.1;
    volume::IsoOptions iso;
    iso.level = level;
    iso.threads = 1;
    auto mesh = volume::marchingCubes(v, iso);
    REQUIRE(mesh);
    const int64_t k = 3;
    const auto& d = v.dims();
    const float zPlane = static_cast<float>(double(k) * v.geometry.spacingMm[2]);
    const Contours c = volume::marchingSquares(v.dataAs<float>() + k * d[0] * d[1], int(d[0]), int(d[1]), level, SaddleRule::JoinInside);
    REQUIRE(c.polylines.size() > 4);
    CHECK(contourAsMeshEdges(c, *mesh, zPlane, v.geometry.spacingMm) == meshTrace(*mesh, zPlane));
}

TEST_CASE("marchingSquares: AsymptoticDecider contours equal the MC33 surface on a voxel plane", "[libvolume][marching-squares][iso]") {
    auto v = saddleField();
    const auto& d = v.dims();
    const int64_t k = GENERATE(2, 3, 4);
    const double level = GENERATE(0.1, 0.25, -0.15);
    float* slice = v.dataAs<float>() + k * d[0] * d[1];
    SECTION("finite values") {}
    SECTION("with NaN voxels (outside) on the plane, some next to saddles") {
        for (int64_t i : {5, 6, 13, 40, 41, 100, 230, 231, 300})
            slice[i] = std::numeric_limits<float>::quiet_NaN();
    }
    SECTION("with samples equal to the level on the plane") {
        for (int64_t i = 3; i < d[0] * d[1]; i += 17) slice[i] = static_cast<float>(level);
    }
    CAPTURE(k, level);
    volume::IsoOptions iso;
    iso.level = static_cast<double>(static_cast<float>(level));
    iso.method = volume::IsoMethod::MC33;
    iso.threads = 1;
    iso.normals = false;
    auto mesh = volume::extractIsosurface(v, iso);
    REQUIRE(mesh);
    const float zPlane = static_cast<float>(double(k) * v.geometry.spacingMm[2]);
    const Segments trace = meshTrace(*mesh, zPlane);
    const Contours decided = volume::marchingSquares(slice, int(d[0]), int(d[1]), iso.level, SaddleRule::AsymptoticDecider);
    REQUIRE(decided.polylines.size() > 4);
    CHECK(contourAsMeshEdges(decided, *mesh, zPlane, v.geometry.spacingMm) == trace);
    if (k == 2 && level == 0.1) {
        // This plane has saddles the decider separates: JoinInside contours differ from the MC33 trace.
        const Contours joined = volume::marchingSquares(slice, int(d[0]), int(d[1]), iso.level, SaddleRule::JoinInside);
        CHECK(contourAsMeshEdges(joined, *mesh, zPlane, v.geometry.spacingMm) != trace);
    }
}

TEST_CASE("marchingSquares: a SliceImage is contoured in its pixel coordinates", "[libvolume][marching-squares]") {
    volume::SliceImage img;
    img.width = 40;
    img.height = 30;
    img.values = image(40, 30, [](double x, double y) { return 9.0 - std::hypot(x - 20, y - 15); });
    const Contours a = volume::marchingSquares(img, 0.0);
    const Contours b = volume::marchingSquares(img.values.data(), 40, 30, 0.0);
    REQUIRE(a.polylines.size() == 1);
    CHECK(a.polylines == b.polylines);
    img.values.pop_back();  // inconsistent size: nothing, not a crash
    CHECK(volume::marchingSquares(img, 0.0).polylines.empty());
}
