// Polygonised implicit surfaces against analytic truth: iso-radii of single sources, union,
// intersection and difference volumes of two spheres (lens formula), smooth union bracketed by
// union and blend, the narrow band, and the blend with a volume's isosurface.
#include <catch2/catch.hpp>

#include <cmath>

#include "MeshCompare.h"
#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/ImplicitPolygonise.h"
#include "isolab/volume/MarchingCubes.h"

using namespace isolab;
using geom::ImplicitField;
using geom::ImplicitKernel;
using geom::ImplicitNode;
using geom::ImplicitOp;
using geom::Vec3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

ImplicitNode sphere(Vec3d centre, double radius, ImplicitKernel kernel, double strength = 1) {
    geom::ImplicitSource s;
    s.centreMm = centre;
    s.radiusMm = radius;
    s.kernel = kernel;
    s.strength = strength;
    return ImplicitNode::leaf(s);
}

double sphereVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

/// Volume of the intersection of two balls of radii R, r with centres d apart (0 < d < R + r).
double lensVolume(double R, double r, double d) {
    if (d <= std::abs(R - r)) return sphereVolume(std::min(R, r));
    return kPi * (R + r - d) * (R + r - d) * (d * d + 2 * d * r - 3 * r * r + 2 * d * R + 6 * r * R - 3 * R * R) / (12 * d);
}

geom::TriangleMesh polygonise(const ImplicitField& field, double resolution, bool narrowBand = false, volume::PolygoniseStats* stats = nullptr) {
    volume::PolygoniseOptions options;
    options.resolutionMm = resolution;
    options.narrowBand = narrowBand;
    auto mesh = volume::polygoniseImplicit(field, options, stats);
    INFO(mesh.errorText());
    REQUIRE(mesh);
    return std::move(*mesh);
}

/// The largest |distance from centre - r| over the vertices, mm.
double radiusError(const geom::TriangleMesh& mesh, Vec3d centre, double r) {
    double worst = 0;
    for (const auto& p : mesh.positions) worst = std::max(worst, std::abs(geom::norm(Vec3d{p[0], p[1], p[2]} - centre) - r));
    return worst;
}

/// Marching cubes on a sampled smooth field misplaces the surface by O(h²) and cuts creases by
/// O(h): the volume error allowed is a mean surface displacement of h/10 over the area.
double volumeTolerance(const geom::TriangleMesh& mesh, double h) { return geom::surfaceAreaMm2(mesh) * h / 10; }

/// A segment metaball, a Blinn ellipsoid and a Wyvill sphere summed: one blobby genus-0 surface.
ImplicitField molecule() {
    geom::ImplicitSource segment;
    segment.shape = geom::SourceShape::Segment;
    segment.startMm = {-10, 0, 0};
    segment.endMm = {10, 0, 0};
    segment.radiusMm = 6;
    segment.kernel = ImplicitKernel::Metaball;
    geom::ImplicitSource ellipsoid;
    ellipsoid.shape = geom::SourceShape::Ellipsoid;
    ellipsoid.centreMm = {10, 0, 0};
    ellipsoid.axesMm = {4, 9, 5};
    ellipsoid.kernel = ImplicitKernel::Blinn;
    return ImplicitField(ImplicitNode::combine(ImplicitOp::Sum, {ImplicitNode::leaf(segment), ImplicitNode::leaf(ellipsoid),
                                                                  sphere({-10, 0, 0}, 9, ImplicitKernel::Wyvill)}),
                         0.4);
}

}  // namespace

TEST_CASE("polygoniseImplicit: a single source's surface lies at the kernel's analytic iso-radius", "[libvolume][implicit]") {
    struct Case {
        ImplicitKernel kernel;
        double radius, strength, level, isoRadius;
    };
    const Case c = GENERATE(
        Case{ImplicitKernel::Wyvill, 10, 1, 0.5, 5},                                          // C(1/2) = 1/2
        Case{ImplicitKernel::Wyvill, 8, 2, 1.0, 4},                                           // strength 2, level 1: again q = 1/2
        Case{ImplicitKernel::Blinn, 4, 1, 0.3, 4 * std::sqrt(std::log(1 / 0.3))},             // exp(-q²) = T
        Case{ImplicitKernel::Metaball, 15, 1, 0.5, 15 * (1 - std::sqrt(2 * 0.5 / 3))},         // (3/2)(1-q)² = T, q > 1/3
        Case{ImplicitKernel::Metaball, 12, 1, 0.8, 12 * std::sqrt((1 - 0.8) / 3)},             // 1 - 3q² = T, q < 1/3
        Case{ImplicitKernel::Distance, 6, 1, 0, 6});
    const double h = 0.4;
    CAPTURE(geom::implicitKernelName(c.kernel), c.radius, c.level, c.isoRadius);
    const Vec3d centre{1.3, -2.1, 0.7};
    const auto mesh = polygonise(ImplicitField(sphere(centre, c.radius, c.kernel, c.strength), c.level), h);
    const auto topology = geom::analyseTopology(mesh);
    CHECK(topology.watertight());
    CHECK(topology.manifold());
    CHECK(topology.components == 1);
    CHECK(topology.eulerCharacteristic == 2);
    CHECK(radiusError(mesh, centre, c.isoRadius) < 0.05 * h);
    CHECK(geom::enclosedVolumeMm3(mesh) == Approx(sphereVolume(c.isoRadius)).margin(volumeTolerance(mesh, h)));
    const Vec3d centroid = geom::enclosedCentroidMm(mesh);
    CHECK(geom::norm(centroid - centre) < 0.01);
}

TEST_CASE("polygoniseImplicit: union, intersection and difference of two spheres match the lens formula", "[libvolume][implicit]") {
    const double r = 5, d = 4, h = 0.25;
    const Vec3d ca{0, 0, 0}, cb{d, 0, 0};
    // Blinn and Wyvill spheres with the same iso-radius 5 at level 0.5: max/min are exact whatever
    // the kernels (ImplicitField.h).
    const auto a = sphere(ca, 2 * r, ImplicitKernel::Wyvill);
    const auto b = sphere(cb, r / std::sqrt(std::log(2.0)), ImplicitKernel::Blinn);
    const double lens = lensVolume(r, r, d);
    const double ball = sphereVolume(r);

    const auto unite = polygonise(ImplicitField(ImplicitNode::combine(ImplicitOp::Union, {a, b}), 0.5), h);
    const auto meet = polygonise(ImplicitField(ImplicitNode::combine(ImplicitOp::Intersection, {a, b}), 0.5), h);
    const auto minus = polygonise(ImplicitField(ImplicitNode::combine(ImplicitOp::Difference, {a, b}), 0.5), h);
    for (const auto* m : {&unite, &meet, &minus}) {
        const auto t = geom::analyseTopology(*m);
        CHECK(t.watertight());
        CHECK(t.manifold());
        CHECK(t.components == 1);
    }
    CHECK(geom::enclosedVolumeMm3(unite) == Approx(2 * ball - lens).margin(volumeTolerance(unite, h)));
    CHECK(geom::enclosedVolumeMm3(meet) == Approx(lens).margin(volumeTolerance(meet, h)));
    CHECK(geom::enclosedVolumeMm3(minus) == Approx(ball - lens).margin(volumeTolerance(minus, h)));
    // The tolerance is far tighter than the differences between the operations.
    CHECK(volumeTolerance(unite, h) < 0.1 * lens);
}

TEST_CASE("polygoniseImplicit: smooth union lies between union and blend", "[libvolume][implicit]") {
    const double h = 0.3;
    const auto a = sphere({0, 0, 0}, 10, ImplicitKernel::Wyvill);
    const auto b = sphere({8, 0, 0}, 10, ImplicitKernel::Wyvill);
    // With level T >= 1.5 k the smooth maximum never exceeds the sum where it reaches T.
    const double k = 0.33;
    const auto unite = polygonise(ImplicitField(ImplicitNode::combine(ImplicitOp::Union, {a, b}), 0.5), h);
    const auto smooth = polygonise(ImplicitField(ImplicitNode::combine(ImplicitOp::SmoothUnion, {a, b}, k), 0.5), h);
    const auto blend = polygonise(ImplicitField(ImplicitNode::combine(ImplicitOp::Sum, {a, b}), 0.5), h);
    const double vu = geom::enclosedVolumeMm3(unite), vs = geom::enclosedVolumeMm3(smooth), vb = geom::enclosedVolumeMm3(blend);
    CAPTURE(vu, vs, vb);
    CHECK(geom::analyseTopology(smooth).watertight());
    CHECK(vs > vu + volumeTolerance(unite, h));
    CHECK(vs < vb - volumeTolerance(blend, h));
}

TEST_CASE("polygoniseImplicit: the narrow band matches the dense grid with a fraction of the samples", "[libvolume][implicit][openvdb]") {
    const double h = 0.5;
    const Vec3d centre{3, -4, 5};
    const ImplicitField field(sphere(centre, 30, ImplicitKernel::Distance), 0);  // r = 30
    volume::PolygoniseStats dense, sparse;
    const auto denseMesh = polygonise(field, h, false, &dense);
    const auto bandMesh = polygonise(field, h, true, &sparse);
    const auto topology = geom::analyseTopology(bandMesh);
    CHECK(topology.watertight());
    CHECK(topology.manifold());
    CHECK(topology.components == 1);
    CHECK(topology.eulerCharacteristic == 2);
    CHECK(radiusError(bandMesh, centre, 30) < 0.05 * h);
    CHECK(geom::enclosedVolumeMm3(bandMesh) == Approx(sphereVolume(30)).margin(volumeTolerance(bandMesh, h)));
    CHECK(geom::enclosedVolumeMm3(bandMesh) == Approx(geom::enclosedVolumeMm3(denseMesh)).epsilon(0.002));
    REQUIRE(bandMesh.hasNormals());
    // Normals point outwards, along the radius.
    for (std::size_t v = 0; v < bandMesh.positions.size(); v += 97) {
        const auto& p = bandMesh.positions[v];
        const Vec3d radial = geom::normalized(Vec3d{p[0], p[1], p[2]} - centre);
        const auto& n = bandMesh.normals[v];
        CHECK(geom::dot(radial, Vec3d{n[0], n[1], n[2]}) > 0.99);
    }
}

TEST_CASE("polygoniseImplicit: the narrow band samples a thin diagonal capsule sparsely", "[libvolume][implicit][openvdb]") {
    geom::ImplicitSource capsule;
    capsule.shape = geom::SourceShape::Segment;
    capsule.startMm = {-30, -30, -30};
    capsule.endMm = {30, 30, 30};
    capsule.radiusMm = 3;
    capsule.kernel = ImplicitKernel::Distance;
    const ImplicitField field(ImplicitNode::leaf(capsule), 0);
    volume::PolygoniseStats dense, sparse;
    const auto denseMesh = polygonise(field, 0.5, false, &dense);
    const auto bandMesh = polygonise(field, 0.5, true, &sparse);
    CAPTURE(dense.samples, sparse.samples, sparse.activeBlocks);
    CHECK(sparse.samples < dense.samples / 4);
    CHECK(geom::analyseTopology(bandMesh).watertight());
    const double length = std::sqrt(3.0) * 60;
    const double truth = kPi * 9 * length + sphereVolume(3);
    CHECK(geom::enclosedVolumeMm3(bandMesh) == Approx(truth).margin(volumeTolerance(bandMesh, 0.5)));
    CHECK(geom::enclosedVolumeMm3(denseMesh) == Approx(truth).margin(volumeTolerance(denseMesh, 0.5)));
}

TEST_CASE("polygoniseImplicit: a blobby molecule is one closed surface in the narrow band too", "[libvolume][implicit][openvdb]") {
    const ImplicitField field = molecule();
    const auto dense = polygonise(field, 0.4, false);
    const auto band = polygonise(field, 0.4, true);
    for (const auto* m : {&dense, &band}) {
        const auto t = geom::analyseTopology(*m);
        CHECK(t.watertight());
        CHECK(t.components == 1);
        CHECK(t.eulerCharacteristic == 2);
    }
    // Two cell tables (the dense path's reference marching cubes; the band's Marching Cubes 33) on the same samples.
    CHECK(geom::enclosedVolumeMm3(band) == Approx(geom::enclosedVolumeMm3(dense)).margin(volumeTolerance(dense, 0.4)));
}

TEST_CASE("polygoniseImplicit: the narrow band is the Marching Cubes 33 surface of the dense samples", "[libvolume][implicit][openvdb]") {
    // A ring of eight distance capsules (a polygonal torus: genus 1) and the blobby molecule (genus 0).
    std::vector<ImplicitNode> links;
    const double ringRadius = 12, tube = 3;
    for (int s = 0; s < 8; ++s) {
        geom::ImplicitSource link;
        link.shape = geom::SourceShape::Segment;
        link.startMm = {ringRadius * std::cos(s * kPi / 4), ringRadius * std::sin(s * kPi / 4), 1.3};
        link.endMm = {ringRadius * std::cos((s + 1) * kPi / 4), ringRadius * std::sin((s + 1) * kPi / 4), 1.3};
        link.radiusMm = tube;
        link.kernel = ImplicitKernel::Distance;
        links.push_back(ImplicitNode::leaf(link));
    }
    const int shape = GENERATE(0, 1, 2);
    const bool ring = shape == 0;
    const double h = GENERATE(0.5, 0.37);
    CAPTURE(shape, h);
    // And a capsule of radius 0.3 h along a face diagonal through grid points: every face it
    // crosses is ambiguous (inside at two opposite corners), where Marching Cubes 33 separates the
    // corners by the face's saddle value: a string of beads, where the reference table joins them.
    geom::ImplicitSource diagonal;
    diagonal.shape = geom::SourceShape::Segment;
    diagonal.startMm = Vec3d{-20, -20, 0} * h;
    diagonal.endMm = Vec3d{20.4, 20.4, 0} * h;
    diagonal.radiusMm = 0.3 * h;
    diagonal.kernel = ImplicitKernel::Distance;
    const ImplicitField field = ring ? ImplicitField(ImplicitNode::combine(ImplicitOp::Union, std::move(links)), 0)
                                : shape == 1 ? molecule() : ImplicitField(ImplicitNode::leaf(diagonal), 0);
    volume::PolygoniseStats stats;
    const auto band = polygonise(field, h, true, &stats);
    auto bounds = field.bounds();
    REQUIRE(bounds);
    auto samples = volume::sampleImplicitField(field, *bounds, h);
    REQUIRE(samples);
    CHECK(stats.gridDims == std::array<int64_t, 3>{samples->dims()[0], samples->dims()[1], samples->dims()[2]});
    volume::IsoOptions iso;
    iso.level = field.level();
    iso.normals = false;
    iso.method = volume::IsoMethod::MC33;
    volume::IsoStatistics met;
    iso.statistics = &met;
    auto dense = volume::extractIsosurface(*samples, iso);
    REQUIRE(dense);
    INFO("ambiguous cells " << met.ambiguousCells << ", interior tests " << met.interiorTests);
    if (shape == 2) {
        CHECK(met.ambiguousCells > 40);
        // The test can tell the tables apart: the reference one joins the beads.
        iso.method = volume::IsoMethod::MarchingCubes;
        auto joined = volume::extractIsosurface(*samples, iso);
        REQUIRE(joined);
        CHECK_FALSE(test::compareMeshes(*joined, band).identical());
    }
    const auto diff = test::compareMeshes(*dense, band);
    INFO(diff.text());
    CHECK(diff.identical());
    const auto t = geom::analyseTopology(band);
    CHECK(t.watertight());
    CHECK(t.manifold());
    if (shape == 2) {
        CHECK(t.components > 40);
        CHECK(t.eulerCharacteristic == 2 * int64_t(t.components));
    } else {
        CHECK(t.components == 1);
        CHECK(t.eulerCharacteristic == (ring ? 0 : 2));
    }
    if (ring) {
        // The mitred tube along the octagon (pi r^2 per mm of perimeter), less at each joint its two
        // outer mitre corners, tan(theta/2) 2r^3/3 each, plus the ball's wedge of angle theta, 2 theta r^3/3.
        const double chord = 2 * ringRadius * std::sin(kPi / 8), theta = kPi / 4, r3 = tube * tube * tube;
        const double truth = kPi * tube * tube * 8 * chord - 8 * (4.0 / 3.0 * std::tan(theta / 2) * r3 - 2.0 / 3.0 * theta * r3);
        CHECK(geom::enclosedVolumeMm3(band) == Approx(truth).margin(volumeTolerance(band, h)));
    }
}

TEST_CASE("polygoniseImplicit: bad fields and options fail with a message", "[libvolume][implicit]") {
    volume::PolygoniseOptions options;
    options.resolutionMm = -1;
    auto bad = volume::polygoniseImplicit(ImplicitField(sphere({0, 0, 0}, 5, ImplicitKernel::Wyvill), 0.5), options);
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.errorText(), Catch::Contains("resolution"));
    auto empty = volume::polygoniseImplicit(ImplicitField(sphere({0, 0, 0}, 5, ImplicitKernel::Wyvill), 2.0));
    REQUIRE_FALSE(empty);
    CHECK_THAT(empty.errorText(), Catch::Contains("empty"));
    // Near the level on the coarse grid (peak 1 between the samples) but no sample reaches it.
    volume::PolygoniseOptions band;
    band.narrowBand = true;
    auto missed = volume::polygoniseImplicit(ImplicitField(sphere({0.25, 0.25, 0.25}, 5, ImplicitKernel::Wyvill), 0.99), band);
    REQUIRE_FALSE(missed);
    CHECK_THAT(missed.errorText(), Catch::Contains("narrow band") && Catch::Contains("empty"));
    options.resolutionMm = 0.01;
    options.budget.bytes = 1 << 20;
    auto big = volume::polygoniseImplicit(ImplicitField(sphere({0, 0, 0}, 50, ImplicitKernel::Wyvill), 0.5), options);
    REQUIRE_FALSE(big);
    CHECK_THAT(big.errorText(), Catch::Contains("budget"));
}

TEST_CASE("volumeDistanceField: a volume's isosurface as a signed distance, closed at the border", "[libvolume][implicit][openvdb]") {
    auto v = volume::Volume::allocate({40, 40, 24}, volume::ScalarType::Int16);
    REQUIRE(v);
    v->geometry.spacingMm = {0.5, 0.5, 1.0};
    v->geometry.originMm = {-10, -10, -12};
    // Sphere of radius 8 at the origin (level 500): the volume cuts it at x = y = 9.5, so it is closed.
    test::fillFromPatient<int16_t>(*v, [](const Vec3d& p) { return test::smoothSphere(p, {0, 0, 0}, 8, 2); });
    volume::VolumeDistanceOptions options;
    options.level = 500;
    options.voxelSizeMm = 0.4;
    options.bandMm = 3;
    auto distance = volume::volumeDistanceField(*v, options);
    INFO(distance.errorText());
    REQUIRE(distance);
    CHECK((*distance)->insideDistanceMm({7, 0, 0}) == Approx(1).margin(0.1));
    CHECK((*distance)->insideDistanceMm({0, 9, 0}) == Approx(-1).margin(0.1));
    CHECK((*distance)->insideDistanceMm({0, 0, 6}) == Approx(2).margin(0.1));
    CHECK((*distance)->insideDistanceMm({0, 0, 0}) > 3);  // clamped deep inside, but inside

    SECTION("union and smooth union with a distance sphere: one watertight mesh") {
        const double r2 = 5, d = 12;
        const ImplicitField ball(sphere({d, 0, 0}, r2, ImplicitKernel::Distance), 0);
        volume::PolygoniseOptions po;
        po.resolutionMm = 0.3;
        auto unite = volume::uniteWithVolumeSurface(*v, 500, ball, 0, po);
        INFO(unite.errorText());
        REQUIRE(unite);
        auto t = geom::analyseTopology(*unite);
        CHECK(t.watertight());
        CHECK(t.components == 1);
        const double truth = sphereVolume(8) + sphereVolume(r2) - lensVolume(8, r2, d);
        CHECK(geom::enclosedVolumeMm3(*unite) == Approx(truth).margin(volumeTolerance(*unite, 0.5)));
        auto smooth = volume::uniteWithVolumeSurface(*v, 500, ball, 2.0, po);
        REQUIRE(smooth);
        t = geom::analyseTopology(*smooth);
        CHECK(t.watertight());
        CHECK(t.components == 1);
        CHECK(geom::enclosedVolumeMm3(*smooth) > geom::enclosedVolumeMm3(*unite) + 5);
        po.narrowBand = true;
        auto band = volume::uniteWithVolumeSurface(*v, 500, ball, 2.0, po);
        INFO(band.errorText());
        REQUIRE(band);
        CHECK(geom::analyseTopology(*band).watertight());
        CHECK(geom::enclosedVolumeMm3(*band) == Approx(geom::enclosedVolumeMm3(*smooth)).epsilon(0.01));
    }
    SECTION("a surface cut by the volume border is closed there") {
        auto cut = volume::Volume::allocate({30, 40, 24}, volume::ScalarType::Float32);
        REQUIRE(cut);
        cut->geometry = v->geometry;
        test::fillFromPatient<float>(*cut, [](const Vec3d& p) { return test::smoothSphere(p, {0, 0, 0}, 8, 2); });
        // x ends at -10 + 29 * 0.5 = 4.5: the sphere is cut there.
        const ImplicitField tiny(sphere({-3, 0, 0}, 1, ImplicitKernel::Distance), 0);
        volume::PolygoniseOptions po;
        po.resolutionMm = 0.4;
        auto mesh = volume::uniteWithVolumeSurface(*cut, 500, tiny, 0, po);
        INFO(mesh.errorText());
        REQUIRE(mesh);
        const auto t = geom::analyseTopology(*mesh);
        CHECK(t.watertight());
        CHECK(t.components == 1);
        CHECK(geom::bounds(*mesh).max.x == Approx(4.75).margin(0.5));  // the NaN border cap, half a voxel out
    }
}
