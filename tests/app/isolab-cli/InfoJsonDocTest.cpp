// docs/info-json.md is the contract of `isolab-cli info`: every documented field is in the real
// output (NIfTI, 4-D NRRD with --volume, DICOM folder), and every field the output has is documented.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "DicomTestFiles.h"
#include "RunProcess.h"
#include "TestSupport.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using nlohmann::json;

namespace {

struct DocField {
    std::string key;   ///< "format", "geometry.tilt_degrees", "series[].uid"
    std::string when;  ///< the table's last column
};

std::vector<DocField> documentedFields() {
    // ISOLAB_TEST_DATA_DIR is <source>/tests/data (which need not exist): the docs are at <source>/docs.
    const auto path = std::filesystem::path(ISOLAB_TEST_DATA_DIR).parent_path().parent_path() / "docs" / "info-json.md";
    std::istringstream in(test::readText(path));
    REQUIRE(in.str().size() > 0);
    std::vector<DocField> fields;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("| `", 0) != 0) continue;
        const auto end = line.find('`', 3);
        const auto lastBar = line.find_last_of('|', line.size() - 2);
        std::string when = line.substr(lastBar + 1, line.size() - lastBar - 2);
        while (!when.empty() && when.front() == ' ') when.erase(0, 1);
        while (!when.empty() && when.back() == ' ') when.pop_back();
        fields.push_back({line.substr(3, end - 3), when});
    }
    return fields;
}

bool hasKey(const json& j, const std::string& key) {
    if (auto dot = key.find("[]."); dot != std::string::npos) {
        const json& array = j.at(key.substr(0, dot));
        if (!array.is_array() || array.empty()) return false;
        for (const auto& item : array)
            if (!hasKey(item, key.substr(dot + 3))) return false;
        return true;
    }
    if (auto dot = key.find('.'); dot != std::string::npos) return j.contains(key.substr(0, dot)) && hasKey(j.at(key.substr(0, dot)), key.substr(dot + 1));
    return j.contains(key);
}

void checkDocumented(const json& j, bool dicom) {
    const auto fields = documentedFields();
    REQUIRE(fields.size() > 20);
    std::set<std::string> topLevel;
    for (const auto& f : fields) {
        CAPTURE(f.key, f.when);
        topLevel.insert(f.key.substr(0, f.key.find_first_of(".[")));
        if (f.when == "always" || (dicom && f.when == "DICOM folders")) CHECK(hasKey(j, f.key));
    }
    for (const auto& [key, value] : j.items()) {
        CAPTURE(key);
        CHECK(topLevel.count(key) == 1);  // the output has nothing the document does not describe
    }
}

test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args); }

}  // namespace

TEST_CASE("isolab-cli info: every field docs/info-json.md documents is in the output (NIfTI), and no other", "[cli][info]") {
    test::TempDir dir;
    auto v = volume::Volume::allocate({6, 5, 4}, volume::ScalarType::Int16);
    REQUIRE(v);
    std::fill_n(v->dataAs<int16_t>(), v->voxelCount(), int16_t{7});
    v->geometry.spacingMm = {0.5, 0.6, 2};
    v->geometry.direction = geom::Mat3d::fromColumns({0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
    const auto path = dir / "v.nii.gz";
    REQUIRE(volume::writeVolume(*v, path));
    const auto r = cli({"info", path.string()});
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    checkDocumented(j, false);
    // The rows of "direction" are the axes' directions (the transpose of ITK's matrix).
    CHECK(j["direction"][0] == json::array({0.0, 1.0, 0.0}));
    CHECK(j["direction"][1] == json::array({-1.0, 0.0, 0.0}));
    CHECK(j["volumes"] == 1);
    CHECK(j["orientation_source"] == "sform");  // ITK's NIfTI writer sets both; sform wins
}

TEST_CASE("isolab-cli info --volume: a 4-D file reports its volume count, without --volume it is refused naming the count", "[cli][info]") {
    test::TempDir dir;
    const auto path = dir / "series.nrrd";
    std::string data;
    for (int n = 0; n < 2 * 3 * 4 * 3; ++n) data.push_back(static_cast<char>(n));
    test::writeBytes(path, "NRRD0004\ntype: uchar\ndimension: 4\nspace: left-anterior-superior\nsizes: 2 3 4 3\n"
                           "space directions: (1,0,0) (0,1,0) (0,0,2) none\nkinds: domain domain domain time\n"
                           "space origin: (1,2,3)\nencoding: raw\n\n" + data);
    const auto refused = cli({"info", path.string()});
    CHECK(refused.status == 3);
    CHECK_THAT(refused.err, Catch::Contains("3 volumes") && Catch::Contains("--volume"));
    const auto r = cli({"info", path.string(), "--volume", "2"});
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    checkDocumented(j, false);
    CHECK(j["volumes"] == 3);
    CHECK(j["volume_index"] == 2);
    CHECK(j["range"] == json::array({48.0, 71.0}));
    CHECK(j["origin"] == json::array({1.0, -2.0, 3.0}));  // LAS → LPS: y changes sign
    CHECK(j["orientation_source"] == "space directions (left-anterior-superior)");
    CHECK(cli({"info", path.string(), "--volume", "3"}).status == 3);
    CHECK(cli({"info", path.string(), "--volume", "-1"}).status == 2);
    const auto iso = cli({"iso", path.string(), "--volume", "1", "--level", "40"});
    CHECK(iso.status == 0);
}

TEST_CASE("isolab-cli info: the DICOM fields docs/info-json.md documents are in the output of a folder", "[cli][info]") {
    test::TempDir dir;
    auto v = volume::Volume::allocate({8, 8, 4}, volume::ScalarType::Int16);
    REQUIRE(v);
    std::fill_n(v->dataAs<int16_t>(), v->voxelCount(), int16_t{100});
    REQUIRE(volume::writeDicomSeries(*v, dir / "series"));
    const auto r = cli({"info", (dir / "series").string()});
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    checkDocumented(j, true);
    CHECK(j["orientation_source"] == "ImageOrientationPatient");
}

TEST_CASE("isolab-cli info and slice: a colour DICOM image reports its colour and slices to an RGB PNG", "[cli][info]") {
    test::TempDir dir;
    std::filesystem::create_directories(dir / "rgb");
    // 4 x 2 pixels: red, green, blue, white / black, grey, yellow, cyan.
    const std::string pixels{"\xff\x00\x00\x00\xff\x00\x00\x00\xff\xff\xff\xff\x00\x00\x00\x80\x80\x80\xff\xff\x00\x00\xff\xff", 24};
    test::writeBytes(dir / "pixels.raw", pixels);
    test::dump2dcm(dir / "rgb", "photo.dcm",
                   "(0008,0016) UI =SecondaryCaptureImageStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.60.1]\n"
                   "(0020,000e) UI [1.2.826.0.1.3680043.9.7.61]\n(0028,0002) US 3\n(0028,0004) CS [RGB]\n(0028,0006) US 0\n"
                   "(0028,0010) US 2\n(0028,0011) US 4\n(0028,0100) US 8\n(0028,0101) US 8\n(0028,0102) US 7\n(0028,0103) US 0\n",
                   dir / "pixels.raw", "OB");
    const auto r = cli({"info", (dir / "rgb").string()});
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    checkDocumented(j, true);
    for (const auto& f : documentedFields())
        if (f.when == "colour images") CHECK(hasKey(j, f.key));
    CHECK(j["colour"]["photometric"] == "RGB");
    CHECK(j["scalar_type"] == "uint8");
    // The luminance of red is round(0.299 * 255) = 76; of white 255; of black 0.
    CHECK(j["range"] == json::array({0.0, 255.0}));
    CHECK(j["geometry"]["placed_in_patient_space"] == false);
    const auto png = dir / "photo.png";
    const auto s = cli({"slice", (dir / "rgb").string(), "-o", png.string()});
    INFO(s.err);
    REQUIRE(s.status == 0);
    const std::string bytes = test::readText(png);
    REQUIRE(bytes.size() > 26);
    CHECK(static_cast<unsigned char>(bytes[25]) == 2);  // IHDR colour type: RGB
}
