// data-synth: the isosurface at the suggested level recovers the analytic truth (a cross-check of
// the phantoms' smooth edge against libvolume's marching cubes).
#include <catch2/catch.hpp>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/MarchingCubes.h"

using namespace isolab;
using namespace isolab::synth;

TEST_CASE("isosurface of each phantom matches its truth", "[synth][iso]") {
    struct Case {
        const char* kind;
        volume::Dims dims;
        std::array<double, 3> spacing;
        double tilt;
        std::vector<int64_t> missing;
        double volumeTolerance, areaTolerance;
    };
    const Case cases[] = {
        {"sphere", {90, 80, 30}, {0.6, 0.7, 2.5}, 0, {}, 0.005, 0.005},
        {"sphere", {64, 64, 40}, {1, 1, 1.5}, 20, {}, 0.005, 0.005},
        {"sphere", {64, 64, 40}, {1, 1, 1.5}, 0, {9, 17, 18}, 0.005, 0.005},
        {"ellipsoid", {96, 80, 48}, {0.8, 0.9, 1.2}, 0, {}, 0.005, 0.005},
        {"torus", {100, 100, 40}, {0.8, 0.8, 1.0}, 0, {}, 0.005, 0.005},
        {"ct-torso", {128, 128, 100}, {3, 3, 3.2}, 0, {}, 0.01, 0.02},
    };
    for (const Case& c : cases) {
        CAPTURE(c.kind, c.tilt, c.missing.size());
        PhantomOptions o = defaultOptions(c.kind);
        o.dims = c.dims;
        o.spacingMm = c.spacing;
        o.tiltDegrees = c.tilt;
        o.missingSlices = c.missing;
        auto p = makePhantom(c.kind, o);
        REQUIRE(p);
        volume::IsoOptions iso;
        iso.level = p->suggestedLevel;
        auto mesh = volume::marchingCubes(p->volume, iso);
        REQUIRE(mesh);
        CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(p->truth.volumeMm3).epsilon(c.volumeTolerance));
        CHECK(geom::surfaceAreaMm2(*mesh) == Approx(p->truth.areaMm2).epsilon(c.areaTolerance));
    }
}
