// A volume over the application's memory budget: --max-memory, the downsampled preview it opens
// as, and its isosurfaces, extracted from the file at full resolution exactly as
// `isolab-cli iso FILE --level L --max-memory SIZE` streams them ([app][preview]); the window's
// side, layers, undo and sessions of such a document under Xvfb ([.gui]).
#include <catch2/catch.hpp>

#include <QLabel>
#include <QStatusBar>
#include <QUndoStack>

#include <nlohmann/json.hpp>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TestSupport.h"
#include "core/CommandLine.h"
#include "core/Document.h"
#include "core/SurfaceSource.h"
#include "docks/GeometryReportPanel.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/StreamedIso.h"

using namespace isolab;
using Catch::Matchers::Contains;

namespace {

/// A data-synth sphere (radius 15 mm, 1000 inside) in 96 × 90 × 48 int16 voxels of 0.8 × 0.9 ×
/// 2.5 mm (810 KiB) as an uncompressed NIfTI file: its voxels are large beside its surface's mesh
/// (about 160 KiB), so a budget can be under the one and over the other.
std::filesystem::path writeLargeSphere(const test::TempDir& dir) {
    const auto path = dir / "sphere.nii";
    const auto run = test::runProcess(ISOLAB_SYNTH, {"sphere", "-o", path.string(), "--dims", "96,90,48", "--spacing", "0.8,0.9,2.5", "--radius", "15"});
    INFO(run.out);
    REQUIRE(run.status == 0);
    return path;
}

/// A budget the file is over on any machine: 3/4 of its voxels besides the extraction's working
/// memory (which grows with the core count), so that it opens as a preview and streams, with
/// room for the mesh.
volume::MemoryBudget budgetFor(const std::filesystem::path& path) {
    auto layout = volume::readRawVolumeLayout(path);
    REQUIRE(layout);
    auto plan = volume::planStreaming(*layout, volume::IsoOptions{});
    REQUIRE(plan);
    return volume::MemoryBudget{plan->fixedBytes + plan->volumeBytes * 3 / 4};
}

/// isolab-cli iso's JSON report for the file at a level with the budget and extra options.
nlohmann::json cliIso(const std::filesystem::path& path, double level, const volume::MemoryBudget& budget, const std::string& extra = {}) {
    const std::string out = test::cliStdout("iso '" + path.string() + "' --level " + std::to_string(level) + " --max-memory " +
                                            std::to_string(budget.bytes) + " " + extra);
    INFO(out);
    return nlohmann::json::parse(out);
}

void checkSameAsCli(const geom::TriangleMesh& mesh, const nlohmann::json& cli) {
    CHECK(cli.at("streamed").get<bool>());
    CHECK(mesh.triangleCount() == cli.at("triangles").get<std::size_t>());
    CHECK(mesh.vertexCount() == cli.at("vertices").get<std::size_t>());
    CHECK(geom::surfaceAreaMm2(mesh) == Approx(cli.at("area_mm2").get<double>()).epsilon(1e-9));
}

}  // namespace

TEST_CASE("parseCommandLine: --max-memory takes isolab-cli's memory sizes", "[app][cli][preview]") {
    CHECK(app::parseCommandLine({"scan.nii", "--max-memory", "2G"})->maxMemoryBytes == uint64_t(2) << 30);
    CHECK(app::parseCommandLine({"--max-memory=1.5GiB"})->maxMemoryBytes == uint64_t(3) << 29);
    CHECK(app::parseCommandLine({"--max-memory", "4096"})->maxMemoryBytes == 4096u);
    CHECK_FALSE(app::parseCommandLine({"scan.nii"})->maxMemoryBytes);
    CHECK_THAT(app::parseCommandLine({"--max-memory", "lots"}).errorText(), Contains("--max-memory") && Contains("not a memory size"));
    CHECK_THAT(app::parseCommandLine({"--max-memory"}).errorText(), Contains("--max-memory needs a size"));
    CHECK_THAT(app::usageText(), Contains("--max-memory SIZE"));
}

TEST_CASE("loadVolumeData: a file over the budget is a preview whose surfaces are the CLI's streamed ones", "[app][preview]") {
    test::TempDir dir;
    const auto path = writeLargeSphere(dir);
    const volume::MemoryBudget budget = budgetFor(path);
    auto data = app::loadVolumeData(path, nullptr, {}, 0, budget);
    REQUIRE(data);
    const auto& report = data->loaded.volume.report;
    REQUIRE(report.preview);
    CHECK(report.preview->fullDims == volume::Dims{96, 90, 48});
    CHECK(data->loaded.volume.dims() == volume::Dims{96 / report.preview->factor, 90 / report.preview->factor, 48 / report.preview->factor});
    CHECK(data->loaded.volume.sizeBytes() <= budget.bytes / 4);
    CHECK_THAT(app::previewNote(*data), Contains("Preview at 1/" + std::to_string(report.preview->factor) + " resolution") &&
                                            Contains("over the memory budget (" + volume::formatBytes(budget.bytes) + ")"));
    const auto source = app::surfaceSource(*data, budget);
    REQUIRE(source.fromFile);
    // The preview stays in memory while a surface streams: the extraction gets the rest of the budget.
    CHECK(source.read.budget.bytes + data->loaded.volume.sizeBytes() == budget.bytes);

    SECTION("plain") {
        auto surface = app::extractSurface(source, 500);
        INFO(surface.errorText());
        REQUIRE(surface);
        checkSameAsCli(surface->mesh, cliIso(path, 500, budget));
    }
    SECTION("largest component, smoothing and decimation") {
        app::SurfacePostProcessing post;
        post.largest = true;
        post.smoothIterations = 4;
        post.decimateFraction = 0.5;
        auto surface = app::extractSurface(source, 400, post);
        INFO(surface.errorText());
        REQUIRE(surface);
        checkSameAsCli(surface->mesh, cliIso(path, 400, budget, "--largest --smooth 4 --decimate 0.5"));
    }
    SECTION("a budget it fits opens it whole, surfaces from memory") {
        auto whole = app::loadVolumeData(path, nullptr, {}, 0, volume::MemoryBudget{uint64_t(1) << 30});
        REQUIRE(whole);
        CHECK_FALSE(whole->loaded.volume.report.preview);
        CHECK(app::previewNote(*whole).empty());
        CHECK_FALSE(app::surfaceSource(*whole, budget).fromFile);
    }
}

TEST_CASE("loadVolumeData: a compressed file over the budget is refused naming the sizes", "[app][preview]") {
    test::TempDir dir;
    const auto path = test::writeSphereVolume(dir.path(), "sphere.nii.gz");
    const auto data = app::loadVolumeData(path, nullptr, {}, 0, volume::MemoryBudget{64 << 10});
    REQUIRE_FALSE(data);
    CHECK_THAT(data.errorText(), Contains("sphere.nii.gz") && Contains("180.0 KiB") && Contains("64.0 KiB") && Contains("cannot be opened as a preview"));
}

TEST_CASE("MainWindow: a volume over the memory budget opens as a preview with full-resolution surfaces", "[.gui]") {
    test::TempDir dir;
    const auto path = writeLargeSphere(dir);
    test::guiApplication();
    app::MainWindow window;
    QStringList errors;
    window.setErrorReporter([&](const QString& title, const QString& text) { errors << title + ": " + text; });
    const volume::MemoryBudget budget = budgetFor(path);
    window.setMemoryBudget(budget);
    window.resize(1200, 850);
    window.show();
    REQUIRE(QTest::qWaitForWindowExposed(&window));
    window.openPath(QString::fromStdString(path.string()));
    REQUIRE(test::waitUntil([&] { return window.document().hasVolume() && !window.loading(); }));
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning() && !window.document().surfaces().empty(); }));
    CHECK(errors.isEmpty());
    REQUIRE(window.showingPreview());
    const auto& data = window.document().data();
    const int64_t k = data.loaded.volume.report.preview->factor;

    // The banner above the views, the status bar and the geometry report say so.
    bool bannerSays = false;
    for (auto* label : window.centralWidget()->findChildren<QLabel*>())
        bannerSays = bannerSays || (label->isVisible() && label->text().startsWith(QStringLiteral("Preview at 1/%1 resolution: the volume").arg(k)));
    CHECK(bannerSays);
    bool statusSays = false;
    for (auto* label : window.statusBar()->findChildren<QLabel*>())
        statusSays = statusSays || label->text().contains(QStringLiteral("triangles (full resolution, streamed from the file)"));
    CHECK(statusSays);
    bool reportSays = false;
    for (const auto& row : app::geometryReportRows(data))
        reportSays = reportSays || (row.field == QStringLiteral("resolution") && row.value.contains(QStringLiteral("preview at 1/%1").arg(k)) &&
                                    row.value.contains(QStringLiteral("96 × 90 × 48")));
    CHECK(reportSays);

    // The default layer and an added one: the file's full-resolution surfaces, as the CLI streams them.
    const auto first = window.document().surfaces().front();
    REQUIRE(first.mesh);
    checkSameAsCli(*first.mesh, cliIso(path, first.level, budget));
    window.addSurface(QStringLiteral("Half"), 250, {0.2, 0.6, 1.0}, 0.5);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning() && window.document().surfaces().size() == 2; }));
    const auto added = window.document().surfaces().back();
    REQUIRE(added.mesh);
    checkSameAsCli(*added.mesh, cliIso(path, 250, budget));
    window.undoStack()->undo();
    CHECK(window.document().surfaces().size() == 1);
    window.undoStack()->redo();
    REQUIRE(window.document().surfaces().size() == 2);

    // A session of the preview reopens as a preview, with the saved meshes.
    const auto session = dir / "preview.isolab.json";
    REQUIRE(window.saveSession(QString::fromStdString(session.string())));
    app::MainWindow reopened;
    reopened.setErrorReporter([&](const QString& title, const QString& text) { errors << title + ": " + text; });
    reopened.setMemoryBudget(budget);
    reopened.resize(1200, 850);
    reopened.show();
    REQUIRE(QTest::qWaitForWindowExposed(&reopened));
    REQUIRE(reopened.openSession(QString::fromStdString(session.string())));
    REQUIRE(test::waitUntil([&] { return reopened.document().surfaces().size() == 2 && !reopened.loading() && !reopened.surfaceJobsRunning(); }));
    CHECK(errors.isEmpty());
    CHECK(reopened.showingPreview());
    CHECK(reopened.document().volume().dims() == window.document().volume().dims());
    REQUIRE(reopened.document().surfaces().back().mesh);
    CHECK(reopened.document().surfaces().back().mesh->triangleCount() == added.mesh->triangleCount());
}

TEST_CASE("MainWindow: a compressed volume over the memory budget is refused and the open one stays", "[.gui]") {
    test::TempDir dir;
    const auto fits = test::writeSphereVolume(dir.path(), "small.nii");
    const auto compressed = test::writeSphereVolume(dir.path(), "sphere.nii.gz");
    test::OpenWindow w(fits);
    QStringList errors;
    w.window.setErrorReporter([&](const QString& title, const QString& text) { errors << title + ": " + text; });
    w.window.setMemoryBudget(volume::MemoryBudget{64 << 10});
    const auto layers = w.window.document().surfaces().size();
    w.window.openPath(QString::fromStdString(compressed.string()));
    REQUIRE(test::waitUntil([&] { return !errors.isEmpty() && !w.window.loading(); }));
    CHECK_THAT(errors.front().toStdString(), Contains("sphere.nii.gz") && Contains("180.0 KiB") && Contains("64.0 KiB"));
    CHECK(w.window.document().data().path == fits);
    CHECK_FALSE(w.window.showingPreview());
    CHECK(w.window.document().surfaces().size() == layers);
}
