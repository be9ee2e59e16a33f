// CSG trees built from scene nodes in the app ([.gui], run under Xvfb like SceneDockTest): two
// spheres made through the primitives panel are combined by the Scene dock's Difference (volume
// = sphere − lens within the voxel error bound plus the tessellation error; the operands are the
// csg node's hidden children, unchanged in the world; undo restores the scene exactly, redo the
// combination), edited in the "CSG node" dock (Intersection previewed live, then applied: the
// lens volume), reordered, ungrouped; an operand re-edited through its panel recomputes the csg
// node in the same undo step; an open operand is refused with its face index; the saved scene
// renders with `isolab-cli render`. With ISOLAB_TEST_SCREENSHOT_DIR set it saves csg-editor.png.
#include <catch2/catch.hpp>

#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QImage>
#include <QPushButton>
#include <QTreeWidget>
#include <QUndoStack>

#include <cmath>
#include <cstdlib>
#include <regex>
#include <string>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "docks/CsgEditor.h"
#include "window/MainWindow.h"
#include "docks/PluginPanels.h"
#include "docks/RenderDock.h"
#include "docks/SceneDock.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "views/SurfaceView.h"

using namespace isolab;
using plugin::NodeId;

namespace {
/// The node's world matrix, row-major (SceneQuery's worldTransform; a bad transform fails the test).
std::array<double, 16> worldMatrix(const plugin::Scene& scene, NodeId id) {
    auto world = plugin::worldTransform(scene, id);
    REQUIRE(world);
    return world->matrix().a;
}
}  // namespace

namespace {

using geom::kPi;
using test::hasModel;
using test::settle;

double sphereVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

/// The lens where spheres of radii @p R and @p r, centres @p d apart (|R − r| < d < R + r), overlap.
double lensVolume(double R, double r, double d) {
    return kPi * (R + r - d) * (R + r - d) * (d * d + 2 * d * r - 3 * r * r + 2 * d * R + 6 * r * R - 3 * R * R) / (12 * d);
}

bool visible(const plugin::Node& node) {
    const plugin::Value* v = node.property("visible");
    return !v || std::get<bool>(*v);
}

std::string text(const plugin::Node& node, const char* key) { return std::get<std::string>(*node.property(key)); }

struct Window : test::PanelsWindow {
    app::CsgEditor* csg = nullptr;
    test::TempDir dir;
    int runs = 0;
    Window() {
        csg = panels->csgEditor();
        REQUIRE(csg);
        sceneDock->show();
    }
    /// A primitive made through the primitives panel's Run (it stays in the scene); its node.
    NodeId primitive(plugin::ParameterValues values) {
        QDockWidget* dock = panels->dockFor("primitives.primitive");
        REQUIRE(dock);
        dock->show();
        panels->stopEditing("primitives.primitive");
        auto* form = panels->formFor("primitives.primitive");
        REQUIRE(form);
        values.set("output", (dir.path() / ("p" + std::to_string(++runs) + ".ply")).string());
        form->setValues(values);
        const NodeId next = panels->scene()->nextId();
        auto* run = dock->findChild<QPushButton*>("run");
        REQUIRE(run);
        run->click();
        REQUIRE(test::waitUntil([&] { return !panels->running(); }));
        settle();
        REQUIRE(errors.isEmpty());
        for (NodeId id : panels->scene()->nodeIds())
            if (id >= next && panels->scene()->node(id).mesh) return id;
        FAIL("the run added no node");
        return plugin::kNoNode;
    }
    NodeId sphere(double radius, plugin::Vec3 centre) {
        plugin::ParameterValues v;
        v.set("kind", std::string("sphere"));
        v.set("radius", radius);
        v.set("centre", centre);
        v.set("segments", std::int64_t{96});
        v.set("rings", std::int64_t{48});
        return primitive(v);
    }
    void click(const char* button) {
        auto* b = sceneDock->findChild<QPushButton*>(button);
        REQUIRE(b);
        REQUIRE(b->isEnabled());
        b->click();
        settle();
    }
    void waitPreview() {
        REQUIRE(test::waitUntil([&] { return !csg->previewBusy(); }));
        settle();
    }
};

/// The tests' window and what they reach through it (test::PanelsFixture).
using Fixture = test::PanelsFixture<Window>;

/// |V(mesh) − V(exact)| of an inscribed sphere tessellation: the polygon error of one operand.
double tessellationError(const plugin::Node& sphere, double radius) {
    return std::abs(sphereVolume(radius) - geom::enclosedVolumeMm3(*sphere.mesh));
}

/// The volume tolerance of a csg result: its area times the voxel error bound (√3/2 voxel), plus
/// the operands' tessellation errors (the polygons lie inside the exact spheres).
double tolerance(const plugin::Node& csgNode, double tessellation) {
    const double voxel = std::get<double>(*csgNode.property("voxel_size"));
    return geom::surfaceAreaMm2(*csgNode.mesh) * std::sqrt(3.0) / 2 * voxel + tessellation;
}

}  // namespace

TEST_CASE_METHOD(Fixture, "CsgEditor: two spheres combined by Difference, edited, reordered, ungrouped, undone", "[.gui]") {

    const double r = 10, d = 12;
    const NodeId a = w.sphere(r, {0, 0, 0});
    const NodeId b = w.sphere(r, {d, 0, 0});
    const double tessellation = tessellationError(scene.node(a), r) + tessellationError(scene.node(b), r);
    CHECK(tessellation < 0.01 * sphereVolume(r));
    const auto worldA = worldMatrix(scene, a), worldB = worldMatrix(scene, b);
    const auto meshA = scene.node(a).mesh, meshB = scene.node(b).mesh;
    const plugin::Scene before = app::csg::detachedCopy(scene);
    const int steps = undo.count();

    // Select a, then b; Difference makes "difference 1" = a − b in a's place.
    REQUIRE(test::waitUntil([&] { return w.sceneDock->itemOf(b) != nullptr; }));
    w.sceneDock->selectNodes({a, b});
    REQUIRE(w.sceneDock->selectedNodes() == std::vector<NodeId>{a, b});
    // The tree's context menu offers the same (enabled with two nodes selected).
    bool menuOffers = false;
    for (QAction* action : w.sceneDock->tree()->actions())
        if (action->text() == "Combine: Difference") menuOffers = action->isEnabled();
    CHECK(menuOffers);
    w.click("combineDifference");
    REQUIRE(w.errors.isEmpty());
    CHECK(undo.count() == steps + 1);
    NodeId c = plugin::kNoNode;
    for (NodeId id : scene.nodeIds())
        if (scene.node(id).type == "csg") c = id;
    REQUIRE(c != plugin::kNoNode);
    const plugin::Node& node = scene.node(c);
    CHECK(node.name == "difference 1");
    CHECK(text(node, "operation") == "difference");
    CHECK(node.parent == scene.rootId());
    CHECK(scene.node(scene.rootId()).children.front() == c);  // a's place
    CHECK(node.children == std::vector<NodeId>{a, b});
    CHECK_FALSE(visible(scene.node(a)));
    CHECK_FALSE(visible(scene.node(b)));
    CHECK(worldMatrix(scene, a) == worldA);
    CHECK(worldMatrix(scene, b) == worldB);
    CHECK(scene.node(a).mesh == meshA);
    CHECK(scene.node(b).mesh == meshB);
    // Default voxel: 1/100 of the largest bounding-box edge (32 mm along x).
    const double voxel = std::get<double>(*node.property("voxel_size"));
    CHECK(voxel == Approx(0.32).epsilon(0.01));
    REQUIRE(node.mesh);
    const double difference = sphereVolume(r) - lensVolume(r, r, d);
    const double vDifference = geom::enclosedVolumeMm3(*node.mesh);
    CAPTURE(vDifference, difference, tolerance(node, tessellation));
    CHECK(std::abs(vDifference - difference) <= tolerance(node, tessellation));
    CHECK(std::abs(vDifference - difference) < 0.02 * difference);  // measured: well inside the bound
    CHECK(hasModel(view, c));
    CHECK_FALSE(hasModel(view, a));
    CHECK_FALSE(hasModel(view, b));
    // Selected after the combination, it is open in the CSG node dock.
    CHECK(w.sceneDock->selectedNode() == c);
    CHECK(w.csg->node() == c);
    CHECK(w.csg->operation() == geom::CsgOperation::Difference);
    CHECK(w.csg->voxelSize() == Approx(voxel));
    const plugin::Scene combined = app::csg::detachedCopy(scene);

    // Undo restores the scene exactly (ids, next id, properties, meshes), redo the combination.
    undo.undo();
    settle();
    CHECK(scene == before);
    CHECK(hasModel(view, a));
    CHECK(hasModel(view, b));
    CHECK_FALSE(hasModel(view, c));
    undo.redo();
    settle();
    CHECK(scene == combined);

    // Intersection in the editor: a live preview (the scene unchanged), Apply commits it.
    w.sceneDock->selectNode(c);
    REQUIRE(w.csg->node() == c);
    w.csg->setOperation(geom::CsgOperation::Intersection);
    w.waitPreview();
    CHECK(scene == combined);
    CHECK(undo.count() == steps + 1);
    REQUIRE(panels.livePreviewOf(c));
    const double lens = lensVolume(r, r, d);
    CHECK(std::abs(geom::enclosedVolumeMm3(*panels.livePreviewOf(c)) - lens) < 0.05 * lens);
    REQUIRE(w.csg->apply());
    settle();
    CHECK(undo.count() == steps + 2);
    CHECK(text(scene.node(c), "operation") == "intersection");
    CHECK_FALSE(panels.livePreviewOf(c));
    const double vLens = geom::enclosedVolumeMm3(*scene.node(c).mesh);
    CAPTURE(vLens, lens, tolerance(scene.node(c), tessellation));
    CHECK(std::abs(vLens - lens) <= tolerance(scene.node(c), tessellation));
    undo.undo();
    settle();
    CHECK(scene == combined);
    CHECK(w.csg->operation() == geom::CsgOperation::Difference);  // the form follows the undo

    // Reordered: b − a (b's mesh with a's lens cut away: centred on the other side).
    w.csg->moveOperand(0, +1);
    CHECK(w.csg->operandOrder() == std::vector<NodeId>{b, a});
    w.waitPreview();
    REQUIRE(w.csg->apply());
    settle();
    CHECK(scene.node(c).children == std::vector<NodeId>{b, a});
    const geom::Bounds reordered = geom::bounds(*scene.node(c).mesh);
    CHECK(reordered.max.x == Approx(d + r).margin(voxel));  // b's far side is kept
    CHECK(reordered.min.x > 0);                              // a is cut away
    undo.undo();
    settle();
    CHECK(scene == combined);

    // Ungroup: the operands back in the csg node's place, visible, unchanged in the world.
    REQUIRE(w.csg->ungroup(c));
    settle();
    CHECK_FALSE(scene.contains(c));
    CHECK(scene.node(a).parent == scene.rootId());
    CHECK(visible(scene.node(a)));
    CHECK(visible(scene.node(b)));
    CHECK(worldMatrix(scene, a) == worldA);
    CHECK(worldMatrix(scene, b) == worldB);
    CHECK(hasModel(view, a));
    CHECK(w.csg->node() == plugin::kNoNode);
    undo.undo();
    settle();
    CHECK(scene == combined);

    // The saved scene keeps the tree (the csg node, its operation and its hidden operands).
    const auto saved = w.dir.path() / "csg.json";
    REQUIRE(panels.saveScene(saved.string()));
    auto loaded = plugin::loadScene(saved.string(), &panels.nodeTypes());
    REQUIRE(loaded);
    REQUIRE(loaded->contains(c));
    CHECK(loaded->node(c).type == "csg");
    CHECK(text(loaded->node(c), "operation") == "difference");
    CHECK(loaded->node(c).children == std::vector<NodeId>{a, b});
    CHECK_FALSE(visible(loaded->node(a)));
    // isolab-cli renders it (exactly, from the children) with the 3-D view's camera.
    const auto exported = w.dir.path() / "csg-render.json";
    REQUIRE(w.window.renderDock()->exportScene(QString::fromStdString(exported.string())));
    const auto png = w.dir.path() / "csg.png";
    const auto cli = test::runProcess(ISOLAB_CLI, {"render", exported.string(), "-o", png.string(), "--width", "64", "--height", "48"},
                                      {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
    CAPTURE(cli.out, cli.err);
    CHECK(cli.status == 0);
    const QImage image(QString::fromStdString(png.string()));
    REQUIRE_FALSE(image.isNull());
    int lit = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) lit += qGray(image.pixel(x, y)) > 20 ? 1 : 0;
    CHECK(lit > 64 * 48 / 20);  // the lens-cut sphere fills part of the picture

    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) {
        w.sceneDock->selectNode(c);
        w.csg->setOperation(geom::CsgOperation::Intersection);
        w.waitPreview();
        w.csg->setOperation(geom::CsgOperation::Difference);
        w.waitPreview();
        w.window.captureWindow().save(QString(shots) + "/csg-editor.png");
        (void)panels.saveScene(std::string(shots) + "/csg-scene.json");  // for isolab-view --snapshot
    }
}

TEST_CASE_METHOD(Fixture, "CsgEditor: re-editing an operand recomputes its csg node in the same undo step", "[.gui]") {
    const double d = 12;
    const NodeId a = w.sphere(10, {0, 0, 0});
    const NodeId b = w.sphere(10, {d, 0, 0});
    const double tessellation = tessellationError(scene.node(a), 10) + tessellationError(scene.node(b), 10);
    REQUIRE(test::waitUntil([&] { return w.sceneDock->itemOf(b) != nullptr; }));
    auto made = w.csg->combine({a, b}, geom::CsgOperation::Difference);
    REQUIRE(made);
    settle();
    const NodeId c = *made;
    const auto oldMesh = scene.node(c).mesh;
    const plugin::Scene combined = app::csg::detachedCopy(scene);
    const int steps = undo.count();

    // a's radius 10 -> 12 through its panel's Apply: a − b grows by the analytic amount.
    w.sceneDock->selectNode(a);
    REQUIRE(panels.editedNode("primitives.primitive") == a);
    auto* radius = qobject_cast<QDoubleSpinBox*>(panels.formFor("primitives.primitive")->editor("radius"));
    REQUIRE(radius);
    radius->setValue(12);
    REQUIRE(panels.apply("primitives.primitive"));
    settle();
    CHECK(w.errors.isEmpty());
    CHECK(undo.count() == steps + 1);
    CHECK(scene.node(c).mesh != oldMesh);
    const double expected = sphereVolume(12) - lensVolume(12, 10, d);
    const double tess = tessellationError(scene.node(a), 12) + tessellationError(scene.node(b), 10);
    const double v = geom::enclosedVolumeMm3(*scene.node(c).mesh);
    CAPTURE(v, expected, tolerance(scene.node(c), tess));
    CHECK(std::abs(v - expected) <= tolerance(scene.node(c), tess));
    CHECK_FALSE(visible(scene.node(a)));
    CHECK(scene.node(a).parent == c);

    // One undo puts back both the operand and the csg node's mesh.
    undo.undo();
    settle();
    CHECK(scene == combined);
    CHECK(scene.node(c).mesh == oldMesh);
    (void)tessellation;
}

TEST_CASE_METHOD(Fixture, "CsgEditor: an open operand is refused with its face index and nothing changes", "[.gui]") {
    const NodeId s = w.sphere(10, {0, 0, 0});
    plugin::ParameterValues open;
    open.set("kind", std::string("cylinder"));
    open.set("radius", 5.0);
    open.set("height", 30.0);
    open.set("caps", false);
    open.set("centre", plugin::Vec3{0, 0, -15});
    const NodeId tube = w.primitive(open);
    const plugin::Scene before = app::csg::detachedCopy(scene);
    const int steps = undo.count();
    REQUIRE(test::waitUntil([&] { return w.sceneDock->itemOf(tube) != nullptr; }));

    w.sceneDock->selectNodes({s, tube});
    w.click("combineUnion");
    REQUIRE(w.errors.size() == 1);
    const std::string message = w.errors.front().toStdString();
    CAPTURE(message);
    CHECK_THAT(message, Catch::Contains("Cannot combine"));
    CHECK_THAT(message, Catch::Contains("(node " + std::to_string(tube) + ")"));
    CHECK(std::regex_search(message, std::regex("face [0-9]+")));
    CHECK(scene == before);
    CHECK(undo.count() == steps);

    // Fewer than two nodes, or a node inside another, are refused too.
    CHECK_FALSE(w.csg->combine({s}, geom::CsgOperation::Union));
    CHECK_FALSE(w.csg->combine({s, scene.rootId()}, geom::CsgOperation::Union));
    CHECK(scene == before);
}

TEST_CASE_METHOD(Fixture, "CsgEditor: operands under transformed groups keep their world placement, deleting an operand recomputes", "[.gui]") {
    const NodeId a = w.sphere(10, {0, 0, 0});
    const NodeId b = w.sphere(10, {12, 0, 0});
    const NodeId e = w.sphere(10, {-12, 0, 0});
    // b inside a group moved 5 mm along y: its world centre is (12, 5, 0).
    auto group = std::make_unique<plugin::AddNodeCommand>(
        plugin::singleNode("group", "moved", {{"transform", plugin::Value(std::vector<double>{1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1, 0, 0, 0, 0, 1})}}));
    auto* adder = group.get();
    REQUIRE(panels.push(std::move(group)));
    const NodeId g = adder->nodeId();
    REQUIRE(panels.push(std::make_unique<plugin::MoveNodeCommand>(b, g)));
    settle();
    const auto worldA = worldMatrix(scene, a), worldB = worldMatrix(scene, b), worldE = worldMatrix(scene, e);
    CHECK(worldB[7] == 5);

    // The csg node goes where b (the first operand) was: inside the group.
    auto made = w.csg->combine({b, a, e}, geom::CsgOperation::Union);
    REQUIRE(made);
    settle();
    const NodeId c = *made;
    CHECK(scene.node(c).name == "union 1");
    CHECK(scene.node(c).parent == g);
    CHECK(scene.node(c).children == std::vector<NodeId>{b, a, e});
    CHECK(worldMatrix(scene, a) == worldA);
    CHECK(worldMatrix(scene, b) == worldB);
    CHECK(worldMatrix(scene, e) == worldE);
    // In the csg node's (the group's) coordinates: a ∪ b ∪ e, b–e apart (24.5 mm), a–b 13 mm, a–e 12 mm.
    double tess = 0;
    for (NodeId id : {a, b, e}) tess += tessellationError(scene.node(id), 10);
    const double expected = 3 * sphereVolume(10) - lensVolume(10, 10, 13) - lensVolume(10, 10, 12);
    const double v = geom::enclosedVolumeMm3(*scene.node(c).mesh);
    CAPTURE(v, expected);
    // Two folds: each re-meshes, so the bound is twice the one-step bound.
    CHECK(std::abs(v - expected) <= 2 * tolerance(scene.node(c), tess));
    const geom::Bounds box = geom::bounds(*scene.node(c).mesh);
    CHECK(box.min.y == Approx(-15).margin(0.5));  // a and e reach y = −10 in the world, −15 in the group
    const plugin::Scene combined = app::csg::detachedCopy(scene);

    // Deleting e (an operand) from the Scene dock recomputes the union without it, one undo step.
    const int steps = undo.count();
    w.sceneDock->selectNode(e);
    w.sceneDock->deleteSelected();
    settle();
    CHECK(undo.count() == steps + 1);
    CHECK_FALSE(scene.contains(e));
    const double two = 2 * sphereVolume(10) - lensVolume(10, 10, 13);
    CHECK(std::abs(geom::enclosedVolumeMm3(*scene.node(c).mesh) - two) <= tolerance(scene.node(c), tess));
    undo.undo();
    settle();
    CHECK(scene == combined);
}

TEST_CASE_METHOD(Fixture, "CsgEditor: a transparent union is drawn as its operands, a merge as one boundary", "[.gui]") {
    const NodeId a = w.sphere(10, {0, 0, 0});
    const NodeId b = w.sphere(10, {12, 0, 0});
    // Glass (transparency 0.6) on the union; b has its own opaque red, which wins on b (as the
    // ray tracer takes a child's material over its parent's).
    plugin::NodeTree glass = plugin::singleNode("material", "Glass", {{"diffuse", plugin::Vec3{0.2, 0.4, 0.9}}, {"transparency", 0.6}});
    auto addGlass = std::make_unique<plugin::AddNodeCommand>(glass);
    auto* glassAdder = addGlass.get();
    REQUIRE(panels.push(std::move(addGlass)));
    const NodeId glassId = glassAdder->nodeId();
    plugin::NodeTree red = plugin::singleNode("material", "Red", {{"diffuse", plugin::Vec3{1, 0, 0}}});
    auto addRed = std::make_unique<plugin::AddNodeCommand>(red);
    auto* redAdder = addRed.get();
    REQUIRE(panels.push(std::move(addRed)));
    REQUIRE(panels.push(std::make_unique<plugin::SetPropertyCommand>(b, "material", plugin::Value(plugin::NodeRef{redAdder->nodeId()}))));
    settle();

    auto made = w.csg->combine({a, b}, geom::CsgOperation::Union);
    REQUIRE(made);
    const NodeId c = *made;
    REQUIRE(panels.push(std::make_unique<plugin::SetPropertyCommand>(c, "material", plugin::Value(plugin::NodeRef{glassId}))));
    settle();
    CHECK(text(scene.node(c), "operation") == "union");
    // The union's payload is the one solid (what exports write): two spheres less their lens.
    REQUIRE(scene.node(c).mesh);
    const double solid = 2 * sphereVolume(10) - lensVolume(10, 10, 12);
    CHECK(std::abs(geom::enclosedVolumeMm3(*scene.node(c).mesh) - solid) < 0.03 * solid);
    // The view draws both operands whole (the inner surfaces of a transparent union show), not the
    // payload: a in the union's glass, b in its own opaque red.
    CHECK_FALSE(hasModel(view, c));
    REQUIRE(hasModel(view, a));
    REQUIRE(hasModel(view, b));
    CHECK(view.modelTriangleCount(a) == static_cast<long long>(scene.node(a).mesh->triangleCount()));
    CHECK(view.modelOpacity(a) == Approx(0.4));
    CHECK(view.modelOpacity(b) == Approx(1.0));
    CHECK_FALSE(visible(scene.node(a)));  // hidden as operands all the same

    // Merge in the editor: the same solid, so no new mesh is computed, and the view draws the one
    // boundary in the glass.
    w.sceneDock->selectNode(c);
    REQUIRE(w.csg->node() == c);
    auto* operation = w.csg->findChild<QComboBox*>("csgOperation");
    REQUIRE(operation);
    REQUIRE(operation->findText("merge") >= 0);
    const auto payload = scene.node(c).mesh;
    operation->setCurrentText("merge");
    w.waitPreview();
    CHECK_FALSE(panels.livePreviewOf(c));
    REQUIRE(w.csg->apply());
    settle();
    CHECK(text(scene.node(c), "operation") == "merge");
    CHECK(w.csg->operationName() == "merge");
    CHECK(hasModel(view, c));
    CHECK_FALSE(hasModel(view, a));
    CHECK_FALSE(hasModel(view, b));
    CHECK(view.modelOpacity(c) == Approx(0.4));
    CHECK(view.modelTriangleCount(c) == static_cast<long long>(payload->triangleCount()));

    // Undo: a union again, drawn as its operands.
    undo.undo();
    settle();
    CHECK(text(scene.node(c), "operation") == "union");
    CHECK_FALSE(hasModel(view, c));
    CHECK(hasModel(view, a));
    CHECK(hasModel(view, b));
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) w.window.captureWindow().save(QString(shots) + "/csg-union.png");
}
