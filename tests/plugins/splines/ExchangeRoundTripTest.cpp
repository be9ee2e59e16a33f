// STEP and IGES round trips of the reference splines: what is written comes back with the same
// degree, knots, control points, weights and names, and the same values (through OCCT).
#include <catch2/catch.hpp>

#include "ExchangeSupport.h"
#include "TempDir.h"

using namespace isolab;
using namespace isolab::test;

namespace {

void checkRoundTrip(const Format& format, const splines::ReadOptions& options) {
    TempDir dir;
    const auto path = dir / (std::string("splines") + format.extension);
    const auto shapes = referenceShapes();
    const Status written = format.write(shapes, path);
    REQUIRE(written);
    const auto read = format.read(path, options);
    INFO(read.errorText());
    REQUIRE(read);
    CHECK(read->size() == shapes.size());
    for (const SplineShape& want : shapes) {
        CAPTURE(format.name, want.name);
        const SplineShape* got = findShape(*read, want.name);
        REQUIRE(got);
        REQUIRE(got->isCurve() == want.isCurve());
        double scale = 0;
        if (want.isCurve()) {
            const auto& w = want.curve();
            const auto& g = got->curve();
            CHECK(geom::checkNurbsCurve(g));
            CHECK(g.degree == w.degree);
            CHECK(knotError(w.knots, g.knots, &scale) < 1e-12);
            CHECK(scale == Approx(1).margin(1e-12));  // neither format reparameterises
            CHECK(pointError(w.points, g.points) < 1e-9);
            CHECK(weightError(w.weights, g.weights) < 1e-12);
            CHECK(g.weights[0] == Approx(1).margin(1e-12));
            CHECK(curveValueError(w, g) < 1e-9);
        } else {
            const auto& w = want.surface();
            const auto& g = got->surface();
            CHECK(geom::checkNurbsSurface(g));
            CHECK(g.degreeU == w.degreeU);
            CHECK(g.degreeV == w.degreeV);
            REQUIRE(g.countU == w.countU);
            REQUIRE(g.countV == w.countV);
            CHECK(knotError(w.knotsU, g.knotsU, &scale) < 1e-12);
            CHECK(scale == Approx(1).margin(1e-12));
            CHECK(knotError(w.knotsV, g.knotsV, &scale) < 1e-12);
            CHECK(scale == Approx(1).margin(1e-12));
            CHECK(pointError(w.points, g.points) < 1e-9);
            CHECK(weightError(w.weights, g.weights) < 1e-12);
            CHECK(surfaceValueError(w, g) < 1e-9);
        }
    }
}

}  // namespace

TEST_CASE("writeStep/readStep: curves and surfaces come back with their knots, points, weights and names", "[splines][step]") {
    const bool isolate = GENERATE(true, false);
    CAPTURE(isolate);
    checkRoundTrip(kStep, {.isolate = isolate});
}

TEST_CASE("writeIges/readIges: curves and surfaces come back with their knots, points, weights and names", "[splines][iges]") {
    const bool isolate = GENERATE(true, false);
    CAPTURE(isolate);
    checkRoundTrip(kIges, {.isolate = isolate});
}

TEST_CASE("readStep: a file written twice reads the same (the writer is deterministic in geometry)", "[splines][step]") {
    TempDir dir;
    const std::vector<SplineShape> one{{"bicubic", bicubicSurface()}};
    REQUIRE(splines::writeStep(one, dir / "a.step"));
    REQUIRE(splines::writeStep(one, dir / "a.step"));  // over an existing file
    const auto read = splines::readStep(dir / "a.step");
    REQUIRE(read);
    REQUIRE(read->size() == 1);
    CHECK(pointError(read->front().surface().points, bicubicSurface().points) < 1e-9);
    // Only the target is left in the folder: no temporary file.
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 1);
}
