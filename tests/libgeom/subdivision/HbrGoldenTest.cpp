// Catmull-Clark and Loop against OpenSubdiv Hbr's golden files (tests/libgeom/subdivision/hbr/README.md):
// Hbr's level 0 is the cage; our levels 1 and 2 must have Hbr's counts, each vertex within 1e-5
// of exactly one of Hbr's, and the same faces under that matching.

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "SubdivisionCompare.h"
#include "isolab/geom/Subdivision.h"

using namespace isolab::geom;

namespace {

PolygonMesh readObj(const std::string& name) {
    std::ifstream in(std::string(ISOLAB_HBR_DIR) + "/" + name);
    REQUIRE(in);
    PolygonMesh m;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        if (tag == "v") {
            double x, y, z;
            s >> x >> y >> z;
            m.points.emplace_back(x, y, z);
        } else if (tag == "f") {
            std::vector<std::uint32_t> face;
            std::string corner;
            while (s >> corner) face.push_back(std::uint32_t(std::stoul(corner.substr(0, corner.find('/'))) - 1));
            m.addFace(face);
        }
    }
    return m;
}

std::set<std::vector<std::uint32_t>> faceSet(const PolygonMesh& m, const std::vector<std::uint32_t>* map) {
    std::set<std::vector<std::uint32_t>> faces;
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        std::vector<std::uint32_t> face;
        for (const auto v : m.face(f)) face.push_back(map ? (*map)[v] : v);
        std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());  // keep the winding
        faces.insert(face);
    }
    return faces;
}

}  // namespace

TEST_CASE("subdivide: Hbr's golden files", "[subdivision][golden]") {
    const auto [shape, scheme, levels] = GENERATE(table<std::string, SubdivisionScheme, int>({
        {"catmark_cube", SubdivisionScheme::CatmullClark, 2},
        {"loop_cube", SubdivisionScheme::Loop, 2},
    }));
    CAPTURE(shape);
    const PolygonMesh cage = readObj(shape + "_level0.obj");
    REQUIRE(checkPolygonMesh(cage));
    for (int level = 1; level <= levels; ++level) {
        CAPTURE(level);
        const PolygonMesh hbr = readObj(shape + "_level" + std::to_string(level) + ".obj");
        SubdivisionOptions options;
        options.levels = level;
        const auto ours = subdivide(cage, scheme, options);
        REQUIRE(ours);
        REQUIRE(ours->vertexCount() == hbr.vertexCount());
        REQUIRE(ours->faceCount() == hbr.faceCount());
        const auto map = test::matchPoints(ours->points, hbr.points, 1e-5);
        REQUIRE(map);
        CHECK(faceSet(*ours, &*map) == faceSet(hbr, nullptr));
    }
}
