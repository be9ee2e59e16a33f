// Bad files fail with a message naming the file and the reason, never a crash or a hang; a failed
// write leaves an existing file as it was.
#include <catch2/catch.hpp>

#include <random>

#include "ExchangeSupport.h"
#include "TempDir.h"

using namespace isolab;
using namespace isolab::test;

namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

std::string garbage(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::string s(n, '\0');
    for (char& c : s) c = static_cast<char>(rng() & 0xff);
    return s;
}

/// A file of the format this library wrote, of the four reference shapes.
std::string goodFile(const Format& format, const TempDir& dir) {
    const auto path = dir / (std::string("good") + format.extension);
    REQUIRE(format.write(referenceShapes(), path));
    return fileText(path);
}

void requireFailure(const Format& format, const std::filesystem::path& path, const std::string& reason) {
    for (const bool isolate : {true, false}) {
        CAPTURE(format.name, path.filename().string(), isolate);
        const auto read = format.read(path, {.isolate = isolate});
        REQUIRE_FALSE(read);
        CHECK_THAT(read.errorText(), Catch::Contains(path.string()) && Catch::Contains(reason));
    }
}

}  // namespace

TEST_CASE("readStep/readIges: missing, empty, foreign, truncated and garbage files fail naming the file and the reason",
          "[splines][step][iges]") {
    const Format& format = GENERATE(std::cref(kStep), std::cref(kIges));
    const std::string kind = format.name;
    TempDir dir;
    const std::string good = goodFile(format, dir);
    const auto at = [&](const char* stem) { return dir / (std::string(stem) + format.extension); };

    requireFailure(format, at("missing"), "does not exist");
    writeText(at("empty"), "");
    requireFailure(format, at("empty"), "empty");
    requireFailure(format, dir.path(), "not a regular file");
    writeText(at("ply"), "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n");
    requireFailure(format, at("ply"), "not a" + std::string(kind == "IGES" ? "n IGES" : " STEP") + " file");
    writeText(at("garbage"), garbage(5000, 7));
    requireFailure(format, at("garbage"), "not a");
    writeText(at("truncated"), good.substr(0, good.size() / 2));
    requireFailure(format, at("truncated"), "truncated");
    // The other format's file under this one's reader.
    writeText(at("other"), goodFile(kind == "STEP" ? kIges : kStep, dir));
    requireFailure(format, at("other"), "not a");
}

TEST_CASE("readStep: a file with a valid header and a garbage body fails naming the file", "[splines][step]") {
    TempDir dir;
    const auto path = dir / "body.step";
    writeText(path, "ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\n" + garbage(3000, 3) + "\nENDSEC;\nEND-ISO-10303-21;\n");
    requireFailure(kStep, path, "");
}

TEST_CASE("readStep/readIges: a file without curves or surfaces fails saying so", "[splines][step][iges]") {
    TempDir dir;
    // A STEP file of a point set alone (a valid product without geometry we read).
    const auto step = dir / "nothing.step";
    writeText(step, R"(ISO-10303-21;
HEADER;
FILE_DESCRIPTION(('no splines'),'2;1');
FILE_NAME('nothing.step','2026-12-21T00:00:00',(''),(''),'','','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));
ENDSEC;
DATA;
#1 = CARTESIAN_POINT('',(1.,2.,3.));
ENDSEC;
END-ISO-10303-21;
)");
    requireFailure(kStep, step, "no curve or surface");
}

TEST_CASE("readStep: a damaged entity reference that crashes OCCT's transfer is contained by the child process", "[splines][step]") {
    TempDir dir;
    std::string text = goodFile(kStep, dir);
    // The circle's first control point (a CARTESIAN_POINT) replaced by a reference to the file's
    // first entity, which is no point: OCCT 7.6 dereferences a null handle (SIGSEGV).
    const std::size_t list = text.find("B_SPLINE_CURVE(2,(#");
    REQUIRE(list != std::string::npos);
    const std::size_t first = list + std::string("B_SPLINE_CURVE(2,(").size();
    text.replace(first, text.find(',', first) - first, "#1");
    const auto path = dir / "damaged.step";
    writeText(path, text);
    const auto read = splines::readStep(path);  // isolated: the default
    if (read) {
        // A later OCCT may refuse the entity cleanly; then the other shapes still come back.
        CHECK(read->size() >= 3);
    } else {
        CHECK_THAT(read.errorText(), Catch::Contains(path.string()) && Catch::Contains("reader"));
    }
}

TEST_CASE("readStep/readIges: mutated files never crash or hang the caller", "[splines][step][iges]") {
    const Format& format = GENERATE(std::cref(kStep), std::cref(kIges));
    TempDir dir;
    const std::string good = goodFile(format, dir);
    std::mt19937 rng(12);
    const auto path = dir / (std::string("mutated") + format.extension);
    int failures = 0;
    for (int i = 0; i < 40; ++i) {
        std::string s = good;
        for (int m = 0; m < 4; ++m) s[rng() % s.size()] = "0123456789.,()#;E-' "[rng() % 20];
        writeText(path, s);
        // Now and then a mutation sends OCCT's STEP parser into a loop: the time limit ends it.
        const auto read = format.read(path, {.timeoutSeconds = 5});
        if (!read) {
            ++failures;
            CHECK_THAT(read.errorText(), Catch::Contains(path.string()));
        } else {
            for (const auto& shape : *read) CHECK((shape.isCurve() ? geom::checkNurbsCurve(shape.curve()) : geom::checkNurbsSurface(shape.surface())));
        }
    }
    CHECK(failures > 0);  // the mutations do break files
}

TEST_CASE("writeStep/writeIges: a failing write leaves an existing file unchanged", "[splines][step][iges]") {
    const Format& format = GENERATE(std::cref(kStep), std::cref(kIges));
    CAPTURE(format.name);
    TempDir dir;
    const auto path = dir / (std::string("keep") + format.extension);
    writeText(path, "previous contents");

    SECTION("an invalid curve is refused before anything is written, naming the shape and the field") {
        NurbsCurve bad = nurbsCircle();
        bad.weights[2] = -1;
        auto shapes = referenceShapes();
        shapes.push_back({"bad circle", bad});
        const Status written = format.write(shapes, path);
        REQUIRE_FALSE(written);
        CHECK_THAT(written.errorText(), Catch::Contains(path.string()) && Catch::Contains("bad circle") && Catch::Contains("weights[2]"));
    }
    SECTION("a curve valid for Nurbs.h that OCCT refuses (an interior knot of multiplicity degree + 1)") {
        NurbsCurve split = cubicDoubleKnot();
        split.knots = {0, 0, 0, 0, 0.5, 0.5, 0.5, 0.5, 1, 1, 1, 1};
        REQUIRE(geom::checkNurbsCurve(split));
        const Status written = format.write({{"split", split}}, path);
        REQUIRE_FALSE(written);
        CHECK_THAT(written.errorText(), Catch::Contains(path.string()) && Catch::Contains("split") && Catch::Contains("OCCT"));
    }
    SECTION("nothing to write") {
        const Status written = format.write({}, path);
        REQUIRE_FALSE(written);
        CHECK_THAT(written.errorText(), Catch::Contains("nothing to write"));
    }
    CHECK(fileText(path) == "previous contents");
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 1);  // no temporary left

    SECTION("a folder that does not exist") {
        const auto nowhere = dir / "no-such-folder" / (std::string("x") + format.extension);
        const Status written = format.write(referenceShapes(), nowhere);
        REQUIRE_FALSE(written);
        CHECK_THAT(written.errorText(), Catch::Contains(nowhere.string()));
        CHECK_FALSE(std::filesystem::exists(nowhere.parent_path()));
    }
}
