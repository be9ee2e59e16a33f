// Label maps and the segmentation tools (Segmentation.h): every figure checked against analytic
// truth on anisotropic, tilted and gapped grids.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "SegmentationGrids.h"
#include "TestSupport.h"
#include "isolab/volume/Segmentation.h"

using namespace isolab;
using geom::Vec3d;
using volume::Label;

namespace {

constexpr double kPi = 3.14159265358979323846;

volume::Volume grid(volume::Dims dims, std::array<double, 3> spacing, double tiltDegrees, const std::vector<int64_t>& gaps,
                    const std::function<double(const Vec3d&)>& f) {
    return test::segmentationGrid<int16_t>(dims, spacing, tiltDegrees, gaps, f);
}

volume::Volume labelsOf(const volume::Volume& image) {
    auto labels = volume::makeLabelMap(image);
    REQUIRE(labels);
    return std::move(*labels);
}

auto ball(Vec3d centre, double radius, double inside = 1000) {
    return [=](const Vec3d& p) { return geom::norm(p - centre) <= radius ? inside : 0.0; };
}

int64_t count(const volume::Volume& labels, Label l) {
    const Label* v = labels.dataAs<Label>();
    return std::count(v, v + labels.voxelCount(), l);
}

}  // namespace

TEST_CASE("A threshold segment measures the sphere's volume on anisotropic, tilted and gapped grids", "[segmentation]") {
    const double r = 14;
    struct Case {
        const char* name;
        std::array<double, 3> spacing;
        double tilt;
        std::vector<int64_t> gaps;
    };
    for (const auto& c : {Case{"anisotropic", {0.6, 0.7, 2.0}, 0, {}}, Case{"tilted", {0.8, 0.8, 1.5}, 20, {}},
                          Case{"gapped", {0.8, 0.8, 1.0}, 0, {30, 31, 32, 40}}}) {
        SECTION(c.name) {
            auto image = grid({64, 64, 64}, c.spacing, c.tilt, c.gaps, ball({0, 0, 0}, r));
            auto labels = labelsOf(image);
            REQUIRE(volume::checkLabelMap(image, labels));
            const int64_t changed = volume::thresholdInto(image, labels, 500, 2000, 3);
            CHECK(changed == count(labels, 3));
            const auto stats = volume::segmentStatistics(image, labels);
            REQUIRE(stats.size() == 1);
            CHECK(stats[0].label == 3);
            CHECK(stats[0].volumeMm3 == Approx(4.0 / 3.0 * kPi * r * r * r).epsilon(0.03));
            CHECK(stats[0].mean == 1000);
            CHECK(stats[0].min == 1000);
            CHECK(stats[0].max == 1000);
            CHECK(stats[0].stddev == Approx(0).margin(1e-9));
            CHECK(geom::norm(stats[0].centroidMm) < 0.5);
            // A second threshold into background only keeps the first segment.
            CHECK(volume::thresholdInto(image, labels, -10, 2000, 4, volume::Overwrite::Background) == image.voxelCount() - changed);
            CHECK(count(labels, 3) == changed);
        }
    }
}

TEST_CASE("A label map of other dims or geometry is refused with the reason", "[segmentation]") {
    auto image = grid({16, 16, 8}, {1, 1, 2}, 0, {}, ball({0, 0, 0}, 4));
    auto other = grid({16, 16, 8}, {1, 1, 2.5}, 0, {}, ball({0, 0, 0}, 4));
    auto labels = labelsOf(other);
    auto ok = volume::checkLabelMap(image, labels);
    REQUIRE_FALSE(ok);
    CHECK_THAT(ok.errorText(), Catch::Contains("geometry differs"));
    auto small = grid({16, 16, 7}, {1, 1, 2}, 0, {}, ball({0, 0, 0}, 4));
    auto smallLabels = labelsOf(small);
    CHECK_THAT(volume::checkLabelMap(image, smallLabels).errorText(), Catch::Contains("16x16x7"));
    CHECK_FALSE(volume::checkLabelMap(image, image));
}

TEST_CASE("The spherical brush is round in millimetres and the disc brush paints one slice", "[segmentation]") {
    auto image = grid({80, 80, 40}, {0.5, 0.6, 2.5}, 15, {}, [](const Vec3d&) { return 0.0; });
    auto labels = labelsOf(image);
    const double r = 8;
    volume::Brush brush{{1, -2, 3}, r, std::nullopt};
    const int64_t painted = volume::paint(labels, brush, 1);
    const auto stats = volume::segmentStatistics(image, labels);
    REQUIRE(stats.size() == 1);
    CHECK(stats[0].voxels == painted);
    CHECK(stats[0].volumeMm3 == Approx(4.0 / 3.0 * kPi * r * r * r).epsilon(0.06));
    CHECK(geom::norm(stats[0].centroidMm - brush.centreMm) < 0.6);
    // Every painted voxel lies within the radius; the voxels just outside do not.
    const Label* v = labels.dataAs<Label>();
    for (int64_t k = 0; k < 40; ++k)
        for (int64_t j = 0; j < 80; ++j)
            for (int64_t i = 0; i < 80; ++i) {
                const double dist = geom::norm(image.geometry.patientFromVoxel(double(i), double(j), double(k)) - brush.centreMm);
                CHECK((v[labels.index(i, j, k)] == 1) == (dist <= r));
            }
    // Erasing with another label given clears nothing; erasing the label clears all.
    CHECK(volume::paint(labels, brush, 0, volume::Overwrite::All, Label(2)) == 0);
    CHECK(volume::paint(labels, brush, 0) == painted);

    // The disc of an axial view: one slice (the nearest along the normal), a disc of radius r there.
    volume::Brush disc{image.geometry.patientFromVoxel(40, 40, 20), r, image.geometry.sliceNormal()};
    const int64_t discCount = volume::paint(labels, disc, 5);
    const auto discStats = volume::segmentStatistics(image, labels);
    REQUIRE(discStats.size() == 1);
    CHECK(discStats[0].firstVoxel[2] == 20);
    CHECK(discStats[0].lastVoxel[2] == 20);
    CHECK(double(discCount) * 0.5 * 0.6 == Approx(kPi * r * r).epsilon(0.05));
}

TEST_CASE("Connected threshold grows one of two spheres from its seed", "[segmentation]") {
    auto image = grid({64, 48, 32}, {1, 1, 1.5}, 0, {},
                      [](const Vec3d& p) { return std::max(ball({-15, 0, 0}, 9)(p), ball({15, 0, 0}, 7, 800)(p)); });
    auto labels = labelsOf(image);
    auto seed = image.geometry.voxelFromPatient({15, 0, 0});
    auto grown = volume::growConnectedThreshold(image, labels, {{std::lround(seed.x), std::lround(seed.y), std::lround(seed.z)}}, 500,
                                                1500, 2);
    REQUIRE(grown);
    // Exactly the voxels of the right sphere (the threshold's count on that side).
    auto reference = labelsOf(image);
    volume::thresholdInto(image, reference, 500, 1500, 1);
    const Label* ref = reference.dataAs<Label>();
    const Label* got = labels.dataAs<Label>();
    int64_t right = 0;
    for (int64_t k = 0; k < 32; ++k)
        for (int64_t j = 0; j < 48; ++j)
            for (int64_t i = 0; i < 64; ++i) {
                const bool isRight = image.geometry.patientFromVoxel(double(i), double(j), double(k)).x > 0;
                const int64_t n = labels.index(i, j, k);
                CHECK((got[n] == 2) == (isRight && ref[n] == 1));
                right += isRight && ref[n] == 1;
            }
    CHECK(*grown == right);
    const auto stats = volume::segmentStatistics(image, labels);
    REQUIRE(stats.size() == 1);
    CHECK(stats[0].mean == 800);

    auto outside = volume::growConnectedThreshold(image, labels, {{64, 0, 0}}, 500, 1500, 2);
    REQUIRE_FALSE(outside);
    CHECK_THAT(outside.errorText(), Catch::Contains("outside the volume"));
    CHECK_FALSE(volume::growConnectedThreshold(image, labels, {}, 500, 1500, 2));
    CHECK_FALSE(volume::growConnectedThreshold(image, labels, {{1, 1, 1}}, 1500, 500, 2));
}

TEST_CASE("Confidence connected finds a noisy sphere from one seed", "[segmentation]") {
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 40);
    auto image = grid({48, 48, 48}, {1, 1, 1}, 0, {}, [&](const Vec3d& p) { return ball({0, 0, 0}, 12, 400)(p) + noise(rng); });
    auto labels = labelsOf(image);
    const auto c = image.geometry.voxelFromPatient({0, 0, 0});
    auto grown = volume::growConfidenceConnected(image, labels, {{std::lround(c.x), std::lround(c.y), std::lround(c.z)}}, {}, 1);
    REQUIRE(grown);
    // Dice against the true ball.
    auto truth = grid({48, 48, 48}, {1, 1, 1}, 0, {}, ball({0, 0, 0}, 12));
    const int16_t* t = truth.dataAs<int16_t>();
    const Label* l = labels.dataAs<Label>();
    int64_t both = 0, a = 0, b = 0;
    for (int64_t n = 0; n < truth.voxelCount(); ++n) {
        a += t[n] > 0;
        b += l[n] == 1;
        both += t[n] > 0 && l[n] == 1;
    }
    CHECK(2.0 * double(both) / double(a + b) > 0.9);
}

TEST_CASE("Islands are counted, the largest kept and the small removed", "[segmentation]") {
    auto image = grid({60, 30, 30}, {1, 1, 1}, 0, {}, [](const Vec3d&) { return 0.0; });
    auto labels = labelsOf(image);
    // Boxes of 5x5x5, 3x3x3 and 2x2x2 voxels, apart; one voxel diagonal to the big box (not face-connected).
    auto box = [&](int64_t i0, int64_t n) {
        for (int64_t k = 10; k < 10 + n; ++k)
            for (int64_t j = 10; j < 10 + n; ++j)
                for (int64_t i = i0; i < i0 + n; ++i) labels.dataAs<Label>()[labels.index(i, j, k)] = 7;
    };
    box(5, 5);
    box(20, 3);
    box(40, 2);
    labels.dataAs<Label>()[labels.index(10, 15, 15)] = 7;  // touches (9, 14, 14) along an edge only
    CHECK(volume::islandSizes(labels, 7) == std::vector<int64_t>{125, 27, 8, 1});
    auto copy = volume::editable(labels);
    REQUIRE(copy);
    CHECK(volume::removeSmallIslands(*copy, 7, 10) == 9);
    CHECK(volume::islandSizes(*copy, 7) == std::vector<int64_t>{125, 27});
    CHECK(volume::keepLargestIsland(labels, 7) == 36);
    CHECK(volume::islandSizes(labels, 7) == std::vector<int64_t>{125});
    CHECK(volume::labelsPresent(labels) == std::vector<Label>{7});
}

TEST_CASE("Opening removes a thin spur and closing fills a small hole, in millimetres", "[segmentation]") {
    auto image = grid({40, 40, 40}, {1, 1, 1}, 0, {}, [](const Vec3d&) { return 0.0; });
    auto labels = labelsOf(image);
    volume::paint(labels, {image.geometry.patientFromVoxel(20, 20, 20), 8, std::nullopt}, 1);
    const int64_t sphere = count(labels, 1);
    Label* v = labels.dataAs<Label>();
    for (int64_t i = 28; i < 38; ++i) v[labels.index(i, 20, 20)] = 1;  // a one-voxel spur
    auto opened = volume::editable(labels);
    REQUIRE(opened);
    volume::openLabel(*opened, 1, 1.5);
    CHECK(opened->dataAs<Label>()[opened->index(33, 20, 20)] == 0);
    CHECK(count(*opened, 1) > sphere * 9 / 10);

    auto holed = volume::editable(labels);
    REQUIRE(holed);
    holed->dataAs<Label>()[holed->index(20, 20, 20)] = 0;
    holed->dataAs<Label>()[holed->index(21, 20, 20)] = 0;
    holed->dataAs<Label>()[holed->index(20, 13, 20)] = 2;  // another segment inside the closing's reach: kept
    CHECK(volume::closeLabel(*holed, 1, 2) >= 2);
    CHECK(holed->dataAs<Label>()[holed->index(20, 20, 20)] == 1);
    CHECK(holed->dataAs<Label>()[holed->index(21, 20, 20)] == 1);
    CHECK(holed->dataAs<Label>()[holed->index(20, 13, 20)] == 2);
}

TEST_CASE("Fill between slices interpolates the drawn discs by shape", "[segmentation]") {
    auto image = grid({64, 64, 30}, {0.5, 0.5, 2}, 0, {}, [](const Vec3d&) { return 0.0; });
    auto labels = labelsOf(image);
    const Vec3d n = image.geometry.sliceNormal();
    const double r0 = 6, r1 = 12;
    volume::paint(labels, {image.geometry.patientFromVoxel(32, 32, 5), r0, n}, 1);
    volume::paint(labels, {image.geometry.patientFromVoxel(32, 32, 15), r1, n}, 1);
    const int64_t filled = volume::fillBetweenSlices(labels, 1);
    CHECK(filled > 0);
    const Label* v = labels.dataAs<Label>();
    for (int64_t k = 5; k <= 15; ++k) {
        const double t = double(k - 5) / 10.0;
        const double r = (1 - t) * r0 + t * r1;
        const int64_t inSlice = std::count(v + k * 64 * 64, v + (k + 1) * 64 * 64, Label(1));
        CHECK(double(inSlice) * 0.25 == Approx(kPi * r * r).epsilon(0.12));
    }
    // Nothing outside the drawn range.
    CHECK(std::count(v, v + 5 * 64 * 64, Label(1)) == 0);
    CHECK(std::count(v + 16 * 64 * 64, v + 30 * 64 * 64, Label(1)) == 0);
}
