// Multi-label surfaces (LabelSurfaces.h): closed meshes whose neighbouring segments share their
// boundary exactly, enclosing exactly their voxels' volume when unsmoothed.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>

#include "SegmentationGrids.h"
#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/LabelSurfaces.h"

using namespace isolab;
using geom::Vec3d;
using volume::Label;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A label map on a grid of @p spacing, tilt (the slice step along the tilted axis) and gaps,
/// labelled by f(patient position).
volume::Volume labelGrid(volume::Dims dims, std::array<double, 3> spacing, double tiltDegrees, const std::vector<int64_t>& gaps,
                         const std::function<Label(const Vec3d&)>& f) {
    return test::segmentationGrid<uint16_t>(dims, spacing, tiltDegrees, gaps, [&](const Vec3d& p) { return double(f(p)); });
}

/// A sphere (label 1) cut by the plane x = 0 into label 1 (x < 0) and 2, with a ball of label 3
/// inside label 2 and a ball of label 4 touching label 1 and 2 and the volume's outside.
Label phantom(const Vec3d& p) {
    if (geom::norm(p - Vec3d{6, 0, 0}) < 4) return 3;
    if (geom::norm(p - Vec3d{0, 0, 12}) < 5) return 4;
    if (geom::norm(p) < 13) return p.x < 0 ? 1 : 2;
    return 0;
}

using Key = std::array<std::array<float, 3>, 3>;

/// The triangles of a mesh by their corner positions, rotated to start at the smallest corner (so
/// equal triangles give equal keys, the same winding kept).
std::multiset<Key> trianglesOf(const geom::TriangleMesh& mesh) {
    std::multiset<Key> out;
    for (const auto& t : mesh.triangles) {
        Key k{mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
        const auto first = std::min_element(k.begin(), k.end()) - k.begin();
        std::rotate(k.begin(), k.begin() + first, k.end());
        out.insert(k);
    }
    return out;
}

Key reversed(Key k) {
    std::swap(k[1], k[2]);
    const auto first = std::min_element(k.begin(), k.end()) - k.begin();
    std::rotate(k.begin(), k.begin() + first, k.end());
    return k;
}

}  // namespace

TEST_CASE("Unsmoothed segment surfaces are closed and enclose exactly their voxels' volume", "[segmentation][labelsurfaces]") {
    struct Case {
        const char* name;
        std::array<double, 3> spacing;
        double tilt;
        std::vector<int64_t> gaps;
    };
    for (const auto& c : {Case{"anisotropic", {0.7, 0.8, 1.9}, 0, {}}, Case{"tilted", {0.9, 0.9, 1.2}, 25, {}},
                          Case{"gapped", {0.8, 0.8, 1.0}, 0, {12, 13, 20, 21, 22}}}) {
        SECTION(c.name) {
            auto labels = labelGrid({44, 40, 40}, c.spacing, c.tilt, c.gaps, phantom);
            volume::LabelSurfaceOptions options;
            options.smoothingIterations = 0;
            auto surfaces = volume::labelSurfaces(labels, options);
            REQUIRE(surfaces);
            REQUIRE(surfaces->size() == 4);
            auto empty = labels;  // statistics need an image: the label map itself serves
            const auto stats = volume::segmentStatistics(empty, labels);
            for (std::size_t n = 0; n < 4; ++n) {
                const auto& s = (*surfaces)[n];
                CHECK(s.label == Label(n + 1));
                const auto topology = geom::analyseTopology(s.mesh);
                CHECK(topology.watertight());
                CHECK(topology.nonManifoldEdges == 0);
                CHECK(geom::enclosedVolumeMm3(s.mesh) == Approx(stats[n].volumeMm3).epsilon(1e-5));
            }
            // The union encloses the volume of all four.
            CHECK(geom::enclosedVolumeMm3((*surfaces)[0].mesh) + geom::enclosedVolumeMm3((*surfaces)[1].mesh) +
                      geom::enclosedVolumeMm3((*surfaces)[2].mesh) + geom::enclosedVolumeMm3((*surfaces)[3].mesh) ==
                  Approx(stats[0].volumeMm3 + stats[1].volumeMm3 + stats[2].volumeMm3 + stats[3].volumeMm3).epsilon(1e-5));
        }
    }
}

TEST_CASE("Neighbouring segments share their boundary triangles exactly, smoothed too", "[segmentation][labelsurfaces]") {
    auto labels = labelGrid({44, 40, 40}, {0.7, 0.8, 1.9}, 10, {}, phantom);
    auto surfaces = volume::labelSurfaces(labels);  // smoothed (the default)
    REQUIRE(surfaces);
    REQUIRE(surfaces->size() == 4);
    std::vector<std::multiset<Key>> sets;
    for (const auto& s : *surfaces) {
        CHECK(geom::analyseTopology(s.mesh).watertight());
        sets.push_back(trianglesOf(s.mesh));
    }
    // Every triangle of label 3 (inside 2) is in label 2's mesh, the other way round.
    for (const auto& k : sets[2]) CHECK(sets[1].count(reversed(k)) == 1);
    // Label 1 and 2 meet on the plane x = 0, label 4 touches both: shared triangles exist both ways.
    auto shared = [&](std::size_t a, std::size_t b) {
        std::size_t n = 0;
        for (const auto& k : sets[a]) n += sets[b].count(reversed(k));
        return n;
    };
    CHECK(shared(0, 1) > 100);
    CHECK(shared(0, 3) > 10);
    CHECK(shared(1, 3) > 10);
    CHECK(shared(0, 2) == 0);
    // Every triangle of a segment is either on the outside (label 0) or on another segment: the
    // triangles each pair shares plus those facing background account for all of them.
    for (std::size_t a = 0; a < 4; ++a) {
        std::size_t onOthers = 0;
        for (std::size_t b = 0; b < 4; ++b)
            if (b != a) onOthers += shared(a, b);
        // Label 3 lies inside label 2: all of it is shared; the others face the outside too.
        if (a == 2)
            CHECK(onOthers == sets[a].size());
        else
            CHECK(onOthers < sets[a].size());
    }
    // Smoothing keeps the volume within a few percent of the voxels' (it moves no corner by more
    // than half a voxel).
    auto voxelStats = volume::segmentStatistics(labels, labels);
    double voxels = 0;
    for (const auto& s : voxelStats) voxels += s.volumeMm3;
    const double whole = geom::enclosedVolumeMm3((*surfaces)[0].mesh) + geom::enclosedVolumeMm3((*surfaces)[1].mesh) +
                         geom::enclosedVolumeMm3((*surfaces)[2].mesh) + geom::enclosedVolumeMm3((*surfaces)[3].mesh);
    CHECK(whole == Approx(voxels).epsilon(0.04));
}

TEST_CASE("Segment surfaces for chosen labels, cancel, and a wrong voxel type", "[segmentation][labelsurfaces]") {
    auto labels = labelGrid({30, 30, 30}, {1, 1, 1}, 0, {}, phantom);
    volume::LabelSurfaceOptions options;
    options.labels = {3};
    auto only = volume::labelSurfaces(labels, options);
    REQUIRE(only);
    REQUIRE(only->size() == 1);
    CHECK((*only)[0].label == 3);
    CHECK(geom::analyseTopology((*only)[0].mesh).components == 1);
    options.progress = [](double) { return false; };
    auto cancelled = volume::labelSurfaces(labels, options);
    REQUIRE_FALSE(cancelled);
    CHECK_THAT(cancelled.errorText(), Catch::Contains("cancelled"));
    auto image = volume::Volume::allocate({4, 4, 4}, volume::ScalarType::Int16);
    REQUIRE(image);
    CHECK_FALSE(volume::labelSurfaces(*image));
}

TEST_CASE("Segments that touch along an edge only get separate vertices there", "[segmentation][labelsurfaces]") {
    auto labels = labelGrid({6, 6, 6}, {1, 1, 1}, 0, {}, [](const Vec3d&) { return Label(0); });
    Label* v = labels.dataAs<Label>();
    v[labels.index(2, 2, 2)] = 1;
    v[labels.index(3, 3, 2)] = 1;  // edge-adjacent to the first
    v[labels.index(3, 2, 3)] = 1;  // edge-adjacent to the first, corner-adjacent to the second
    volume::LabelSurfaceOptions options;
    options.smoothingIterations = 0;
    auto surfaces = volume::labelSurfaces(labels, options);
    REQUIRE(surfaces);
    REQUIRE(surfaces->size() == 1);
    const auto topology = geom::analyseTopology((*surfaces)[0].mesh);
    CHECK(topology.watertight());
    CHECK(topology.components == 3);
    CHECK((*surfaces)[0].mesh.triangleCount() == 3 * 12);
    CHECK(geom::enclosedVolumeMm3((*surfaces)[0].mesh) == Approx(3.0));
}
