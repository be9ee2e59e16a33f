// GUI/CLI parity (issue 11, "one parameter system"): every registered algorithm, run from the
// application's plugin panels and from `isolab-cli run ALGORITHM --name=value`, writes the same
// file byte for byte. The parameter values are given once, as text, and parsed by the parameter
// table both front ends are made from. A newly registered algorithm without an entry in the table
// below fails the test.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <iterator>
#include <map>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/Primitives.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;

namespace {

std::string bytesOf(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeText(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

/// A STEP file without its HEADER section: FILE_NAME carries the file's (temporary) name and the
/// time of writing, the DATA section is what the algorithm made.
std::string stepData(const std::string& bytes) {
    const auto header = bytes.find("HEADER;"), end = bytes.find("ENDSEC;", header);
    return header == std::string::npos || end == std::string::npos ? bytes : bytes.substr(0, header) + bytes.substr(end);
}

/// A DICOM file's elements as DCMTK's dcmdump prints them, all values in full, without the UIDs,
/// dates and times each write makes afresh (and their group lengths).
std::string dicomContent(const std::filesystem::path& file) {
    const auto dump = test::runProcess("dcmdump", {"-q", "+L", file.string()});
    REQUIRE(dump.status == 0);
    std::istringstream lines(dump.out);
    std::string line, kept;
    while (std::getline(lines, line))
        if (line.find(") UI ") == std::string::npos && line.find(") DA ") == std::string::npos && line.find(") TM ") == std::string::npos &&
            line.find(") DT ") == std::string::npos && line.find(") UL ") == std::string::npos)
            kept += line + "\n";
    return kept;
}

}  // namespace

TEST_CASE("GUI/CLI parity: every registered algorithm writes the same file from its panel and from isolab-cli run", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);  // before the shared plugin host loads
    test::guiApplication();
    test::PanelsWindow w;
    test::TempDir dir;
    const auto mesh = dir / "ball.ply";
    REQUIRE(geom::writeMesh(geom::uvSphere({.radius = 5, .rings = 8, .segments = 12}), mesh, geom::MeshFormat::Ply));
    writeText(dir / "napkin.csg.json", R"({"voxel_mm": 1.0, "root": {"op": "difference", "children": [
        {"primitive": "sphere", "radius": 10},
        {"primitive": "cylinder", "radius": 4, "height": 30, "transform": {"translate": [0, 0, -15]}}]}})");
    const std::filesystem::path data = ISOLAB_TEST_DATA_DIR;
    const std::filesystem::path scenes = std::filesystem::path(ISOLAB_TEST_DATA_DIR).parent_path().parent_path() / "data-synth" / "scenes";
    // sweeps.curves sweeps curve nodes of the document: the same scene is the window's document and
    // the CLI's --scene (node ids as saved): a NURBS circle path and a closed square section.
    const auto curvesDoc = dir / "curves.json";
    std::string pathNode, sectionNode;
    {
        plugin::Scene curves;
        const auto add = [&](const std::string& name, std::map<std::string, plugin::Value> properties) {
            plugin::NodeTree tree = plugin::singleNode("curve", name, std::move(properties));
            curves.assignIds(tree);
            const plugin::NodeId id = tree.nodes[0].id;
            REQUIRE(curves.insertTree(std::move(tree), curves.rootId()));
            return std::to_string(id);
        };
        auto ring = geom::nurbsCircle({0, 0, 0}, 15);
        REQUIRE(ring);
        pathNode = add("ring", plugin::curveProperties(*ring));
        sectionNode = add("square", {{"kind", std::string("polyline")}, {"points", std::vector<double>{-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0}},
                                     {"closed", true}});
        REQUIRE(plugin::saveScene(curves, curvesDoc));
        auto loaded = plugin::loadScene(curvesDoc);
        REQUIRE(loaded);
        REQUIRE(w.panels->replaceScene(loaded->state(), "Open scene 'curves.json'"));
    }
    // Extra command-line arguments of an algorithm (beside its parameter values).
    const std::map<std::string, std::vector<std::string>> cliExtras = {{"sweeps.curves", {"--scene=" + curvesDoc.string()}}};
    // Values as a user types them (besides "output"), by algorithm id.
    const std::map<std::string, std::map<std::string, std::string>> samples = {
        {"example.scale-mesh", {{"input", mesh.string()}, {"factor", "3"}, {"about", "origin"}}},
        {"primitives.primitive", {{"kind", "torus"}, {"major", "20"}, {"minor", "5"}}},
        {"primitives.csg", {{"spec", (dir / "napkin.csg.json").string()}}},
        {"sweeps.sweep", {{"spec", (scenes / "flume.sweep.json").string()}}},
        {"sweeps.extrude", {{"height", "12"}, {"twist", "45"}, {"end-scale", "0.5"}}},
        {"sweeps.revolve", {{"angle", "270"}, {"segments", "24"}}},
        {"sweeps.curves", {{"path", pathNode}, {"section", sectionNode}, {"twist", "90"}, {"path-samples", "40"}}},
        {"implicit.blobs", {{"sources", "-6,0,0,10,6,0,0,8"}, {"kernel", "metaball"}, {"level", "0.4"}, {"resolution", "1"}}},
        {"raytracer.render", {{"input", (data / "scenes" / "csg-reflection.pov").string()}, {"width", "48"}, {"height", "32"}}},
        // The built-in algorithms (plugins/builtin), the app's generated panels of isolab-cli's verbs.
        {"volume.info", {{"input", (data / "sphere-48.nii.gz").string()}}},
        {"volume.iso", {{"input", (data / "sphere-48.nii.gz").string()}, {"level", "0.5"}, {"smooth", "2"}, {"largest", "true"}}},
        {"volume.slice", {{"input", (data / "sphere-48.nii.gz").string()}, {"axis", "coronal"}, {"window", "1"}, {"wl", "0.5"}}},
        {"volume.implicit", {{"spec", (dir / "two.implicit.json").string()}, {"resolution", "1"}}},
        {"volume.merge", {{"pieces", (dir / "pieces").string()}}},
        // Segmentation: a grown segment, measured and meshed from the label map written below.
        {"volume.segment", {{"input", (data / "sphere-48.nii.gz").string()}, {"tool", "grow"}, {"seed", "0,0,0"}, {"lower", "500"}, {"upper", "2000"}, {"label", "3"}}},
        {"volume.segment_stats", {{"input", (data / "sphere-48.nii.gz").string()}, {"labels", (dir / "labels.nrrd").string()}}},
        {"volume.segment_surfaces", {{"input", (dir / "labels.nrrd").string()}, {"label", "2"}, {"smooth", "4"}}},
        {"volume.segment_export", {{"input", (data / "sphere-48.nii.gz").string()}, {"labels", (dir / "labels.nrrd").string()}, {"description", "parity"}}},
        // The splines plugin: STEP outputs compared without their header (stepData); the file verbs
        // and the edits read the sphere written below (the edits also act on --node, a scene node,
        // which this file mode leaves aside).
        {"splines.curve", {{"shape", "ellipse"}, {"radius", "12"}, {"minor-radius", "4"}}},
        {"splines.surface", {{"shape", "torus"}, {"radius", "20"}, {"minor-radius", "5"}, {"tolerance", "0.05"}}},
        {"splines.tessellate", {{"input", (dir / "sphere.step").string()}, {"tolerance", "0.05"}}},
        {"splines.convert", {{"input", (dir / "sphere.igs").string()}}},
        {"splines.evaluate", {{"input", (dir / "sphere.step").string()}, {"u", "0.1,0.5"}, {"v", "0.25,0.75"}}},
        {"splines.insert-knot", {{"input", (dir / "sphere.step").string()}, {"u", "0.3"}, {"direction", "v"}}},
        {"splines.elevate-degree", {{"input", (dir / "sphere.step").string()}, {"by", "1"}}},
        {"splines.refine", {{"input", (dir / "sphere.step").string()}, {"per-span", "2"}}},
        // The subdivision plugin: the cage file written below, quads kept in the OBJ.
        {"subdivision.surface", {{"input", (dir / "cube.obj").string()}, {"levels", "2"}, {"creases", "0,1,2.5"}, {"corners", "7,10"}}},
        {"subdivision.curve", {{"points", "0,0,0,10,0,10,20,0,0,30,0,10"}, {"scheme", "four-point"}, {"levels", "2"}}},
        // The radiosity plugin: the Cornell box document scene, baked into a coloured PLY.
        {"radiosity.solve", {{"input", (scenes / "cornell-box.scene.json").string()}, {"solver", "gauss-seidel"}, {"element-size", "200"}}},
        // The animation plugin: a two-joint arm (written below) as a keyed figure, the ball skinned
        // to it, IK on the figure, a small cloth dropped on a floor.
        {"animation.mocap", {{"input", (dir / "arm.bvh").string()}, {"up", "y"}, {"fps", "10"}}},
        {"animation.skin", {{"input", mesh.string()}, {"motion", (dir / "arm.bvh").string()}, {"up", "y"}, {"time", "0.5"}}},
        {"animation.ik", {{"input", (dir / "arm.scene.json").string()}, {"effector", "Elbow_End"}, {"target", "30,60,10"}, {"time", "0.5"}}},
        {"animation.cloth", {{"input", (dir / "ball.scene.json").string()}, {"particles", "5"}, {"size", "50"}, {"frames", "4"}}},
        {"animation.animate", {{"input", (dir / "arm.scene.json").string()}, {"fps", "4"}, {"width", "32"}, {"height", "24"}}},
        {"animation.gltf", {{"input", (dir / "arm.bvh").string()}, {"mesh", mesh.string()}, {"up", "y"}, {"fps", "4"}}},
        {"animation.fluid", {{"input", (dir / "ball.scene.json").string()}, {"tank", "200,100,150"}, {"cell", "25"}, {"liquid", "75,100,100"}, {"frames", "3"}}},
        {"animation.smoke", {{"input", (dir / "ball.scene.json").string()}, {"cells", "12,10,14"}, {"cell", "10"}, {"source-radius", "25"},
                             {"source-centre", "60,50,30"}, {"vorticity", "0.2"}, {"frames", "3"}}},
    };
    writeText(dir / "ball.scene.json", R"({"format": "isolab-scene", "version": 1, "root": 1, "next_id": 3, "nodes": [
        {"id": 1, "type": "group", "name": "Scene", "children": [2]},
        {"id": 2, "type": "primitive", "name": "ball", "properties": {"shape": "sphere", "radius": 20.0}}]})");
    writeText(dir / "arm.bvh", "HIERARCHY\nROOT Shoulder\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                               " JOINT Elbow\n {\n  OFFSET 50 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 50 0 0\n  }\n }\n}\n"
                               "MOTION\nFrames: 2\nFrame Time: 1\n0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 90 0 0\n");
    {
        const auto figure = test::runProcess(ISOLAB_CLI, {"mocap", (dir / "arm.bvh").string(), "--up", "y", "-o", (dir / "arm.scene.json").string()},
                                             {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
        INFO(figure.err);
        REQUIRE(figure.status == 0);
    }
    {
        const auto labels = test::runProcess(ISOLAB_CLI, {"segment", (data / "sphere-48.nii.gz").string(), "--lower", "500", "--upper", "2000",
                                                          "--label", "2", "-o", (dir / "labels.nrrd").string()},
                                             {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
        INFO(labels.err);
        REQUIRE(labels.status == 0);
    }
    // volume.merge stitches the pieces of `iso --piece`: two of the sphere.
    std::filesystem::create_directories(dir / "pieces");
    for (const char* piece : {"0/2", "1/2"}) {
        const auto made = test::runProcess(ISOLAB_CLI, {"iso", (data / "sphere-48.nii.gz").string(), "--level", "0.5", "--piece", piece, "-o",
                                                        (dir / "pieces" / (std::string("p") + piece[0] + ".ply")).string()},
                                           {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
        INFO(made.err);
        REQUIRE(made.status == 0);
    }
    writeText(dir / "cube.obj", "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
                                "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
    for (const char* file : {"sphere.step", "sphere.igs"}) {
        const auto made = test::runProcess(ISOLAB_CLI, {"surface", "--shape", "sphere", "--radius", "8", "-o", (dir / file).string()},
                                           {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
        INFO(made.err);
        REQUIRE(made.status == 0);
    }
    const std::map<std::string, std::string> splineExtensions{{"splines.curve", ".step"}, {"splines.convert", ".step"}, {"splines.evaluate", ".json"},
                                                              {"splines.insert-knot", ".step"}, {"splines.elevate-degree", ".step"}, {"splines.refine", ".step"}};
    writeText(dir / "two.implicit.json", R"({"level": 0.5, "sources": [
        {"type": "point", "centre": [-4, 0, 0], "radius": 8, "kernel": "metaball"},
        {"type": "point", "centre": [4, 0, 0], "radius": 6, "kernel": "wyvill"}]})");
    // The DICOM network algorithms write nothing without a peer, and this test starts none (their
    // runs against a real Orthanc are tests/libvolume/net, isolab-cli's included). What both front
    // ends must share here is the failure: the same closed port (1: nothing listens there), the
    // same message, exit 3 from the CLI. pacs-receive listens on its port and fails for lack of a
    // sender (or, if the port is taken, for that) the same way from both.
    const auto dicomFolder = dir / "dicom-series";
    {
        const auto made = test::runProcess(ISOLAB_SYNTH, {"sphere", "-o", dicomFolder.string(), "--format", "dicom", "--dims", "8,8,2"});
        INFO(made.err);
        REQUIRE(made.status == 0);
    }
    const std::map<std::string, std::string> closedPeer{{"host", "127.0.0.1"}, {"port", "1"}, {"aet", "PACS"}, {"timeout", "5"}};
    const auto withPeer = [&](std::map<std::string, std::string> own) {
        own.insert(closedPeer.begin(), closedPeer.end());
        return own;
    };
    const std::string closedUrl = "http://127.0.0.1:1/dicom-web";
    const std::map<std::string, std::map<std::string, std::string>> networkSamples = {
        {"dicom.echo", withPeer({})},
        {"dicom.find", withPeer({{"level", "series"}, {"modality", "CT"}})},
        {"dicom.get", withPeer({{"series-uid", "2.25.1"}, {"output", (dir / "pacs-get").string()}})},
        {"dicom.move", withPeer({{"series-uid", "2.25.1"}, {"receive-port", "47113"}, {"output", (dir / "pacs-move").string()}})},
        {"dicom.store", withPeer({{"input", dicomFolder.string()}})},
        {"dicom.receive", {{"port", "47114"}, {"count", "1"}, {"timeout", "1"}, {"output", (dir / "pacs-receive").string()}}},
        {"dicomweb.find", {{"url", closedUrl}, {"patient-id", "ISOLAB0001"}, {"timeout", "5"}}},
        {"dicomweb.get", {{"url", closedUrl}, {"study-uid", "2.25.1"}, {"series-uid", "2.25.1.1"}, {"output", (dir / "web-get").string()},
                          {"timeout", "5"}}},
    };
    // A sample's values parsed by the algorithm's table, and the same values as CLI options.
    const auto parseSample = [](const std::vector<plugin::ParameterSpec>& parameters, const std::map<std::string, std::string>& sample,
                                plugin::ParameterValues& values, std::vector<std::string>& args) {
        for (const auto& [name, text] : sample) {
            const plugin::ParameterSpec* spec = plugin::findParameter(parameters, name);
            REQUIRE(spec);
            auto value = plugin::parseParameterValue(*spec, text);
            INFO(value.errorText());
            REQUIRE(value);
            values.set(name, *value);
            args.push_back("--" + name + "=" + text);
        }
    };
    const plugin::Registry& registry = w.panels->registry();
    int compared = 0, networkCompared = 0;
    for (const plugin::Algorithm* algorithm : registry.algorithms()) {
        const std::string id = algorithm->info().id;
        CAPTURE(id);
        if (networkSamples.count(id)) {
            const auto parameters = algorithm->parameters();
            plugin::ParameterValues values;
            std::vector<std::string> args{"run", id};
            parseSample(parameters, networkSamples.at(id), values, args);
            auto ran = w.panels->runQuietly(id, values);
            REQUIRE_FALSE(ran);
            const auto run = test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
            CHECK(run.status == 3);
            CHECK_THAT(run.err, Catch::Contains(ran.errorText()));
            ++networkCompared;
            continue;
        }
        REQUIRE(samples.count(id));
        const auto parameters = algorithm->parameters();
        const std::string ext = splineExtensions.count(id)                           ? splineExtensions.at(id)
                                : id == "raytracer.render" || id == "volume.slice" ? ".png"
                                : id == "animation.animate"                         ? ".mp4"
                                : id == "animation.gltf"                            ? ".glb"
                                : id == "animation.smoke" || id == "volume.segment" ? ".nrrd"
                                : id == "volume.info" || id == "volume.segment_stats" || id == "subdivision.curve" || id == "animation.mocap" || id == "animation.ik" ? ".json"
                                : id == "subdivision.surface"                       ? ".obj"
                                : id == "volume.segment_export"                     ? ".dcm"
                                                                                    : ".ply";
        const auto gui = dir / (id + ".gui" + ext), cli = dir / (id + ".cli" + ext);

        plugin::ParameterValues values;
        std::vector<std::string> args{"run", id, "--output=" + cli.string()};
        parseSample(parameters, samples.at(id), values, args);
        if (cliExtras.count(id)) args.insert(args.end(), cliExtras.at(id).begin(), cliExtras.at(id).end());
        values.set("output", plugin::Value(gui.string()));
        auto ran = w.panels->run(id, values);
        INFO(ran.errorText());
        REQUIRE(ran);
        const auto run = test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
        INFO(run.err);
        REQUIRE(run.status == 0);
        REQUIRE(std::filesystem::exists(gui));
        REQUIRE(std::filesystem::exists(cli));
        CHECK(std::filesystem::file_size(gui) > 0);
        if (ext == ".step") CHECK(stepData(bytesOf(gui)) == stepData(bytesOf(cli)));
        else if (ext == ".dcm") CHECK(dicomContent(gui) == dicomContent(cli));
        else CHECK(bytesOf(gui) == bytesOf(cli));
        ++compared;
    }
    CHECK(compared == static_cast<int>(samples.size()));
    CHECK(networkCompared == static_cast<int>(networkSamples.size()));
    CHECK(w.errors.isEmpty());
}
