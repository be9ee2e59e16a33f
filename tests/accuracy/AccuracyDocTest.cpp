// docs/accuracy.md: every case is measured again and must meet the analytic truth within the
// bounds the page states (Accuracy.h), and the page must say what is measured now.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "Accuracy.h"

using namespace isolab;

namespace {

const std::vector<accuracy::Row>& measuredRows() {
    static const auto rows = [] {
        std::vector<accuracy::Row> all;
        for (const auto& c : accuracy::cases()) {
            auto row = accuracy::measure(c);
            INFO(c.id << ": " << row.errorText());
            REQUIRE(row);
            all.push_back(*row);
        }
        return all;
    }();
    return rows;
}

std::string accuracyPage() {
    // ISOLAB_TEST_DATA_DIR is <source>/tests/data: the docs are at <source>/docs.
    const auto path = std::filesystem::path(ISOLAB_TEST_DATA_DIR).parent_path().parent_path() / "docs" / "accuracy.md";
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST_CASE("docs/accuracy.md: the phantom isosurfaces meet the analytic truth", "[accuracy]") {
    REQUIRE(measuredRows().size() == 18);
    for (const auto& r : measuredRows()) {
        CAPTURE(r.c.id, r.volumeError(), r.areaError(), r.maxDistanceMm, r.euler, r.components);
        CHECK(std::abs(r.volumeError()) <= r.volumeBound());
        CHECK(std::abs(r.areaError()) <= r.areaBound());
        CHECK(r.maxDistanceMm <= r.distanceBoundMm());
        // The acceptance bound of the foundation (tests/app/isolab-cli/SynthIsoTest.cpp) on 1 mm voxels, whatever the chordal bound.
        if (r.c.grid == "1 mm") CHECK(std::abs(r.volumeError()) <= 0.01);
        CHECK(r.watertight);
        CHECK(r.manifold);
        CHECK(r.components == 1);
        CHECK(r.euler == 2 - 2 * r.truth.genus);
        CHECK(r.genus == r.truth.genus);
        CHECK(r.withinBounds());
    }
}

TEST_CASE("docs/accuracy.md: the truth is the formulas' (sphere, torus, ellipsoid)", "[accuracy]") {
    for (const auto& c : accuracy::cases()) {
        CAPTURE(c.id);
        const auto truth = accuracy::analyticTruth(c);
        auto phantom = synth::makePhantom(c.shape, c.options);
        REQUIRE(phantom);
        CHECK(truth.volumeMm3 == Approx(phantom->truth.volumeMm3).epsilon(1e-9));
        CHECK(truth.areaMm2 == Approx(phantom->truth.areaMm2).epsilon(1e-8));  // ellipsoid: Legendre vs quadrature
    }
}

TEST_CASE("docs/accuracy.md: the page states what the code measures now", "[accuracy]") {
    const std::string page = accuracyPage();
    REQUIRE_FALSE(page.empty());
    const auto stated = accuracy::parseTable(page);
    std::map<std::string, accuracy::StatedRow> byId;
    for (const auto& s : stated) byId[s.id] = s;
    INFO("regenerate with scripts/accuracy");
    REQUIRE(stated.size() == measuredRows().size());
    for (const auto& r : measuredRows()) {
        CAPTURE(r.c.id);
        REQUIRE(byId.count(r.c.id) == 1);
        const auto& s = byId[r.c.id];
        CHECK(s.triangles == r.triangles);
        CHECK(s.vertices == r.vertices);
        CHECK(s.euler == r.euler);
        CHECK(s.genus == r.genus);
        CHECK(s.watertight == r.watertight);
        CHECK(s.manifold == r.manifold);
        // Printed to three decimals: within one unit of the last digit.
        CHECK(std::abs(s.volumeErrorPercent - 100 * r.volumeError()) <= 1.01e-3);
        CHECK(std::abs(s.areaErrorPercent - 100 * r.areaError()) <= 1.01e-3);
        CHECK(std::abs(s.distanceMm - r.maxDistanceMm) <= 1.01e-3);
    }
}
