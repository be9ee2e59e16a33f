// The registry's video exporters (plugin API 1.4, VideoExporter.h): checked when a plugin
// registers them like the other kinds (ids unique across plugins and within one, extensions
// present and lower case, a function), found by extension, owned and listed per plugin; a plugin
// without one (the example) loads as before. The animation plugin's real FFmpeg exporter is
// tested with its video (tests/plugins/animation/VideoTest.cpp).
#include <catch2/catch.hpp>

#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/VideoExporter.h"

using namespace isolab;
using namespace isolab::plugin;

namespace {
/// A registration entry: these tests look the exporters up and never open a file.
VideoExporter exporter(std::string id, std::vector<std::string> extensions, bool withFunction = true) {
    VideoExporter e{std::move(id), "Test video", std::move(extensions), {}};
    if (withFunction)
        e.open = [](const std::filesystem::path& path, const VideoFormat&, Context&) -> Result<std::unique_ptr<VideoSink>> {
            return Result<std::unique_ptr<VideoSink>>::failure("this registration test writes no video", path.string());
        };
    return e;
}
}  // namespace

TEST_CASE("Registry: video exporters are found by extension, owned by their plugin and listed in its contribution", "[plugins][registry]") {
    Registry registry;
    Registrar r("video-one");
    r.addVideoExporter(exporter("video-one.mp4", {".mp4", ".mov"}));
    r.addVideoExporter(exporter("video-one.other", {".mov", ".webm"}));
    REQUIRE(registry.add(std::move(r)));
    REQUIRE(registry.videoExporters().size() == 2);
    const VideoExporter* mp4 = registry.videoExporterFor("out/clip.MP4");  // case-insensitive
    REQUIRE(mp4);
    CHECK(mp4->id == "video-one.mp4");
    CHECK(registry.videoExporterFor("clip.mov")->id == "video-one.mp4");  // the first registered that takes it
    CHECK(registry.videoExporterFor("clip.webm")->id == "video-one.other");
    CHECK(registry.videoExporterFor("clip.gif") == nullptr);
    CHECK(registry.videoExporterFor("clip") == nullptr);
    CHECK(registry.ownerOf("video exporter", "video-one.mp4") == "video-one");
    CHECK(registry.ownerOf("mesh exporter", "video-one.mp4").empty());
    CHECK(registry.contributionOf("video-one").videoExporters == std::vector<std::string>{"video-one.mp4", "video-one.other"});
    CHECK(registry.contributionOf("video-one").exporters.empty());  // mesh and scene exporters only
    registry.clear();
    CHECK(registry.videoExporters().empty());
    CHECK(registry.videoExporterFor("clip.mp4") == nullptr);
}

TEST_CASE("Registry: duplicate video exporter ids, missing extensions and functions are refused as a whole", "[plugins][registry]") {
    Registry registry;
    Registrar first("video-one");
    first.addVideoExporter(exporter("video.mp4", {".mp4"}));
    REQUIRE(registry.add(std::move(first)));

    Registrar second("video-two");
    second.addVideoExporter(exporter("video-two.ok", {".mkv"}));
    second.addVideoExporter(exporter("video.mp4", {".avi"}));          // taken by video-one
    second.addVideoExporter(exporter("video-two.twice", {".mov"}));
    second.addVideoExporter(exporter("video-two.twice", {".webm"}));   // twice in one registration
    second.addVideoExporter(exporter("video-two.none", {}));           // no extension
    second.addVideoExporter(exporter("video-two.upper", {".MP4"}));    // not lower case
    second.addVideoExporter(exporter("video-two.nofn", {".ogv"}, false));
    second.addVideoExporter(exporter("Bad Id", {".flv"}));
    const auto status = registry.add(std::move(second));
    REQUIRE_FALSE(status);
    std::string all;
    for (const auto& d : status.diagnostics()) all += d.message + "\n";
    CAPTURE(all);
    CHECK(status.diagnostics().size() == 6);
    for (const char* expected : {"video exporter id 'video.mp4' is already registered by 'video-one'", "video exporter id 'video-two.twice' is registered twice",
                                 "video exporter 'video-two.none' lists no extensions", "extension '.MP4' must be lower case",
                                 "video exporter 'video-two.nofn' has no function", "video exporter id 'Bad Id' is invalid"})
        CHECK_THAT(all, Catch::Contains(expected));
    // Nothing of the refused registration is kept, not even its valid exporter.
    CHECK(registry.videoExporters().size() == 1);
    CHECK(registry.videoExporterFor("a.mkv") == nullptr);
    CHECK(registry.contributionOf("video-two").videoExporters.empty());

    // An id is unique per kind: a mesh exporter may share a video exporter's id.
    Registrar third("video-three");
    third.addMeshExporter({"video.mp4", "Mesh", {".xyz"}, [](const geom::TriangleMesh&, const std::filesystem::path&, Context&) { return Status(Ok{}); }});
    CHECK(registry.add(std::move(third)));
}

TEST_CASE("PluginHost: a plugin without video exporters (the example) loads and lists none", "[plugins][host]") {
    PluginHost host;
    REQUIRE(host.loadPlugin(ISOLAB_EXAMPLE_PLUGIN));
    REQUIRE(host.loaded().size() == 1);
    CHECK(host.failed().empty());
    CHECK(host.loaded().front().contribution.videoExporters.empty());
    CHECK(host.registry().algorithm("example.scale-mesh") != nullptr);
    CHECK(host.registry().videoExporters().empty());
    CHECK_THAT(pluginReport(host), !Catch::Contains("video exporters:"));
}
