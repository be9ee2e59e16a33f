// Viewer state without a window: measurements, window/level, sessions, and the fast reslicer
// against the reference volume::reslice.
#include <catch2/catch.hpp>

#include <cmath>

#include "TestSupport.h"
#include "core/Session.h"
#include "core/ViewerState.h"
#include "isolab/volume/SliceImage.h"
#include "isolab/volume/SliceReslicer.h"

using namespace isolab;
using namespace isolab::app;

TEST_CASE("Measurement: distance and angle in LPS mm", "[app][state]") {
    Measurement d{1, Measurement::Kind::Distance, {{0, 0, 0}, {3, 4, 12}}};
    CHECK(d.value() == Approx(13));
    CHECK(d.text() == "13.00 mm");
    Measurement a{2, Measurement::Kind::Angle, {{10, 0, 0}, {0, 0, 0}, {0, 0, 5}}};
    CHECK(a.value() == Approx(90));
    Measurement incomplete{3, Measurement::Kind::Angle, {{0, 0, 0}}};
    CHECK(std::isnan(incomplete.value()));
}

TEST_CASE("window/level: CT presets and drags", "[app][state]") {
    const auto& presets = ctWindowLevelPresets();
    REQUIRE(presets.size() == 4);
    CHECK(presets[0].value == WindowLevel{80, 40});
    CHECK(presets[2].value == WindowLevel{1500, -600});
    CHECK(presets[3].value == WindowLevel{1800, 400});
    const auto wl = dragWindowLevel({400, 40}, 100, -50, 500, 2000);
    CHECK(wl.window == Approx(800));
    CHECK(wl.level == Approx(-160));
    CHECK(dragWindowLevel({10, 0}, -1000, 0, 100, 100).window > 0);
}

TEST_CASE("session: JSON round trip is exact; bad sessions are rejected with a message", "[app][state]") {
    SessionState s;
    s.dataPath = "/data/ct scan.nii.gz";
    s.windowLevel = {1800.5, 400.25};
    s.crosshairMm = {1.0 / 3.0, -2.5, 1e-7};
    s.layout = ViewLayout::OneByThree;
    s.focusView = 2;
    s.oblique = true;
    s.obliqueAnglesDegrees = {1.0 / 3.0, -45.5};
    s.camera = {{1, 2, 3}, {4, 5, 6}, {0, 0, 1}, 30, 12.5, true};
    SurfaceLayer layer;
    layer.name = "Bone";
    layer.level = 300.125;
    layer.colour = {0.1, 0.2, 0.3};
    layer.opacity = 0.45;
    s.surfaces = {layer};
    s.measurements = {Measurement{0, Measurement::Kind::Angle, {{1, 2, 3}, {0.1, 0.2, 0.3}, {-1, -2, -3.75}}}};
    const auto back = sessionFromJson(sessionToJson(s));
    REQUIRE(back);
    CHECK(back->dataPath == s.dataPath);
    CHECK(back->windowLevel == s.windowLevel);
    CHECK(back->crosshairMm == s.crosshairMm);
    CHECK(back->layout == ViewLayout::OneByThree);
    CHECK(back->focusView == 2);
    CHECK(back->oblique);
    CHECK(back->obliqueAnglesDegrees == s.obliqueAnglesDegrees);
    CHECK(back->camera.position == s.camera.position);
    CHECK(back->camera.parallelScale == 12.5);
    REQUIRE(back->surfaces.size() == 1);
    CHECK(back->surfaces[0].level == 300.125);
    CHECK(back->surfaces[0].colour == layer.colour);
    REQUIRE(back->measurements.size() == 1);
    CHECK(back->measurements[0].pointsMm == s.measurements[0].pointsMm);

    CHECK_FALSE(sessionFromJson("{"));
    CHECK_THAT(sessionFromJson(R"({"format":"isolab-session","version":99,"dataPath":"x"})").errorText(), Catch::Contains("version 99"));
    CHECK_FALSE(sessionFromJson(R"({"format":"isolab-session","version":1})"));
}

TEST_CASE("resliceFast: the same image as volume::reslice, axis-aligned, sheared and gapped", "[app][reslice]") {
    auto allocated = volume::Volume::allocate({40, 36, 20}, volume::ScalarType::Int16);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = {0.7, 0.8, 2.5};
    v.geometry.originMm = {-14, -14, -24};
    const int variant = GENERATE(0, 1, 2);
    CAPTURE(variant);
    if (variant == 1) {  // gantry tilt: the slice step leans in y
        const double t = 15 * M_PI / 180;
        v.geometry.direction.setColumn(2, geom::normalized({0, std::sin(t), std::cos(t)}));
    } else if (variant == 2) {  // gaps: uneven slice positions
        for (int k = 0; k < 20; ++k) v.geometry.slicePositionsMm.push_back({-14, -14, -24 + 2.5 * k + (k > 10 ? 5.0 : 0.0)});
    }
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return 10 * p.x - 7 * p.y + 3 * p.z + 0.2 * p.x * p.z; });
    for (const auto axis : {volume::SliceAxis::Axial, volume::SliceAxis::Coronal, volume::SliceAxis::Sagittal}) {
        CAPTURE(volume::sliceAxisName(axis));
        const auto ext = volume::patientExtentAlong(v, volume::sliceAxisNormal(axis));
        const double position = ext[0] + 0.37 * (ext[1] - ext[0]);
        const auto reference = volume::reslice(v, axis, position);
        const auto fast = volume::resliceFast(v, axis, position, 0, 2);
        REQUIRE(reference);
        REQUIRE(fast);
        REQUIRE(fast->width == reference->width);
        REQUIRE(fast->height == reference->height);
        int mismatches = 0;
        for (std::size_t i = 0; i < fast->values.size(); ++i) {
            const float a = fast->values[i], b = reference->values[i];
            if (std::isnan(a) != std::isnan(b) || (!std::isnan(a) && std::abs(a - b) > 1e-2f * std::max(1.0f, std::abs(b)))) ++mismatches;
        }
        CHECK(mismatches == 0);
    }
}

TEST_CASE("resliceOblique: samples the plane through the centre with square pixels", "[app][reslice]") {
    auto allocated = volume::Volume::allocate({50, 50, 30}, volume::ScalarType::Float32);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = {1, 1, 2};
    v.geometry.originMm = {-24.5, -24.5, -29};
    test::fillFromPatient<float>(v, [](const geom::Vec3d& p) { return p.x + 2 * p.y + 3 * p.z; });
    const geom::Vec3d right = geom::normalized({1, 1, 0}), down = geom::normalized({0, 0.3, -1});
    const auto s = volume::resliceOblique(v, {1, 2, 3}, right, down, 0.5, 41, 31, 2);
    REQUIRE(s);
    CHECK(geom::dot(s->rightMm, s->downMm) == Approx(0).margin(1e-12));
    const auto centre = s->patientAt(20, 15);
    CHECK(geom::norm(centre - geom::Vec3d{1, 2, 3}) < 1e-9);
    // A linear field is reproduced exactly by trilinear interpolation.
    for (const auto& [x, y] : {std::pair{0, 0}, std::pair{20, 15}, std::pair{40, 30}, std::pair{7, 22}}) {
        const auto p = s->patientAt(x, y);
        CHECK(s->at(x, y) == Approx(p.x + 2 * p.y + 3 * p.z).margin(1e-3));
    }
    CHECK_FALSE(volume::resliceOblique(v, {0, 0, 0}, right, right * 2.0, 0.5, 10, 10));
    CHECK_FALSE(volume::resliceOblique(v, {0, 0, 0}, right, down, 0.5, 0, 10));
}
