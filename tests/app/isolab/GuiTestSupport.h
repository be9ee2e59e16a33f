#pragma once
// One QApplication for every in-process widget test ([.gui]), with settings in a private folder.
#include <catch2/catch.hpp>

#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QImage>
#include <QMouseEvent>
#include <QSettings>
#include <QSurfaceFormat>
#include <QTest>
#include <QUndoStack>
#include <QWheelEvent>

#include <QVTKOpenGLNativeWidget.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <variant>

#include "TestSupport.h"
#include "window/MainWindow.h"
#include "docks/PluginPanels.h"
#include "docks/SceneDock.h"
#include "views/SurfaceView.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::test {

inline QApplication& guiApplication() {
    static int argc = 1;
    static char name[] = "test_app";
    static char* argv[] = {name, nullptr};
    // Never destroyed: tearing Qt down among the static destructors after VTK's crashes.
    static QApplication* app = [] {
        QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
        QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
        auto* a = new QApplication(argc, argv);
        QApplication::setOrganizationName(QStringLiteral("IsolabTest"));
        QApplication::setApplicationName(QStringLiteral("IsolabTest"));
        const auto settingsDir = std::filesystem::temp_directory_path() / ("isolab-test-settings-" + std::to_string(::getpid()));
        QSettings::setDefaultFormat(QSettings::IniFormat);
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, QString::fromStdString(settingsDir.string()));
        return a;
    }();
    return *app;
}

/// Processes events until ready() or the timeout (ms); returns ready().
inline bool waitUntil(const std::function<bool()>& ready, int timeoutMs = 30000) {
    QElapsedTimer timer;
    timer.start();
    while (!ready() && timer.elapsed() < timeoutMs) QTest::qWait(10);
    return ready();
}

/// Shows @p window at @p width × @p height pixels and waits until it is exposed.
inline void showWindow(QWidget& window, int width = 1200, int height = 850) {
    window.resize(width, height);
    window.show();
    REQUIRE(QTest::qWaitForWindowExposed(&window));
}

/// Opens @p path (a file or a DICOM folder) in @p window and waits until its volume is loaded.
inline void openVolume(app::MainWindow& window, const std::filesystem::path& path) {
    window.openPath(QString::fromStdString(path.string()));
    REQUIRE(waitUntil([&] { return window.document().hasVolume() && !window.loading(); }));
}

/// Lets queued signals and timers of a few event-loop turns run.
inline void settle() {
    for (int i = 0; i < 5; ++i) QTest::qWait(5);
}

/// Whether the 3-D view shows the model of scene node @p id.
inline bool hasModel(const app::SurfaceView& view, std::uint64_t id) {
    for (int m : view.modelIds())
        if (static_cast<std::uint64_t>(m) == id) return true;
    return false;
}

/// Node @p node's property @p key, which the test requires to be there and to hold a T.
template <class T>
T propertyOf(const plugin::Node& node, const std::string& key) {
    const plugin::Value* v = node.property(key);
    REQUIRE(v);
    REQUIRE(std::holds_alternative<T>(*v));
    return std::get<T>(*v);
}

/// The primitives panel's "kind" and "radius" editors in its @p form (both required).
struct PrimitiveEditors {
    QComboBox* kind = nullptr;
    QDoubleSpinBox* radius = nullptr;
};

inline PrimitiveEditors primitiveEditors(const plugin::ParameterForm* form) {
    REQUIRE(form);
    PrimitiveEditors e{qobject_cast<QComboBox*>(form->editor("kind")), qobject_cast<QDoubleSpinBox*>(form->editor("radius"))};
    REQUIRE(e.kind);
    REQUIRE(e.radius);
    return e;
}

/// isolab-cli's standard output for @p args (a shell command line; stderr dropped).
inline std::string cliStdout(const std::string& args) {
    std::string out;
    FILE* pipe = ::popen((std::string("'") + ISOLAB_CLI + "' " + args + " 2>/dev/null").c_str(), "r");
    REQUIRE(pipe);
    char buffer[4096];
    while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
    ::pclose(pipe);
    return out;
}

/// A sphere of radius 15 mm centred at (5, −4, 6) LPS mm in 64 × 60 × 24 voxels of 0.8 × 0.9 ×
/// 2.5 mm, written as @p dir / @p name.
inline std::filesystem::path writeSphereVolume(const std::filesystem::path& dir, const char* name = "sphere.nii.gz") {
    auto v = allocatedVolume({64, 60, 24}, volume::ScalarType::Int16, {0.8, 0.9, 2.5}, {-25.2, -26.55, -28.75});
    fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return smoothSphere(p, {5, -4, 6}, 15, 1.5); });
    const auto path = dir / name;
    REQUIRE(volume::writeVolume(v, path));
    return path;
}

/// A shown main window with the plugins loaded from the build (ISOLAB_PLUGIN_PATH, set before the
/// shared plugin host loads) and the plugin panels' error dialogs collected in @c errors.
/// The application and the plugin path, made before the window (a base is built before members).
struct GuiApplicationFirst {
    GuiApplicationFirst() {
        ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
        guiApplication();
    }
};
struct PanelsWindow : GuiApplicationFirst {
    app::MainWindow window;
    app::PluginPanels* panels = nullptr;
    app::SceneDock* sceneDock = nullptr;
    QStringList errors;
    explicit PanelsWindow(int width = 1400, int height = 900) {
        showWindow(window, width, height);
        panels = window.pluginPanels();
        REQUIRE(panels);
        panels->setErrorReporter([this](const QString& title, const QString& text) { errors << title + ": " + text; });
        sceneDock = panels->sceneDock();
        REQUIRE(sceneDock);
    }
};

/// Adds a sphere primitive of @p radius about the origin to @p w's scene and selects it in the
/// shown Scene dock (so the Timeline and the editors take it); its node id.
inline plugin::NodeId addSelectedBall(PanelsWindow& w, double radius, std::int64_t resolution = 24) {
    REQUIRE(w.panels->push(std::make_unique<plugin::AddNodeCommand>(plugin::singleNode(
        "primitive", "ball",
        {{"shape", plugin::Value(std::string("sphere"))}, {"radius", plugin::Value(radius)}, {"resolution", plugin::Value(resolution)}}))));
    settle();
    const plugin::NodeId ball = w.panels->scene()->findByType("primitive").back();
    w.sceneDock->show();
    w.sceneDock->selectNode(ball);
    settle();
    return ball;
}

/// The fixture of the scene-editing tests (TEST_CASE_METHOD): the window @c w (a PanelsWindow or
/// a test's own kind of one) and what the tests reach through it: its plugin panels, 3-D view,
/// undo stack and scene.
template <class W>
struct PanelsFixture {
    W w;
    app::PluginPanels& panels = *w.panels;
    app::SurfaceView& view = *w.window.surfaceView();
    QUndoStack& undo = *w.window.undoStack();
    const plugin::Scene& scene = *panels.scene();
};

/// A shown 1200 × 850 main window that has opened @p path and extracted its default surface.
struct OpenWindow : GuiApplicationFirst {
    app::MainWindow window;
    explicit OpenWindow(const std::filesystem::path& path) {
        showWindow(window);
        openVolume(window, path);
        REQUIRE(waitUntil([&] { return !window.surfaceJobsRunning() && !window.document().surfaces().empty(); }));
        QTest::qWait(50);
    }
};

/// Helpers of the main-window tests (MainWindow*Test.cpp, ObliqueViewTest.cpp): synthetic mouse
/// and wheel events, the sphere volume and the opened window; `using namespace test::gui;`.
namespace gui {

/// A sphere of radius 15 mm (1000 inside, 0 outside) centred at (5, −4, 6) LPS mm in
/// 0.8 × 0.9 × 2.5 mm voxels.
inline std::filesystem::path writeSphere(const TempDir& dir, const char* name = "sphere.nii.gz") { return writeSphereVolume(dir.path(), name); }

using Window = OpenWindow;

inline void mouse(QWidget* w, QEvent::Type type, QPointF pos, Qt::MouseButton button, Qt::MouseButtons buttons,
                  Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QMouseEvent event(type, pos, w->mapToGlobal(pos.toPoint()), button, buttons, modifiers);
    QApplication::sendEvent(w, &event);
}

inline void drag(QWidget* w, QPointF from, QPointF to, Qt::MouseButton button) {
    mouse(w, QEvent::MouseButtonPress, from, button, button);
    for (int i = 1; i <= 10; ++i) mouse(w, QEvent::MouseMove, from + (to - from) * (i / 10.0), Qt::NoButton, button);
    mouse(w, QEvent::MouseButtonRelease, to, button, Qt::NoButton);
}

inline void click(QWidget* w, QPointF pos) {
    mouse(w, QEvent::MouseButtonPress, pos, Qt::LeftButton, Qt::LeftButton);
    mouse(w, QEvent::MouseButtonRelease, pos, Qt::LeftButton, Qt::NoButton);
}

inline void wheel(QWidget* widget, int delta, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    const QPointF pos(widget->width() / 2.0, widget->height() / 2.0);
    QWheelEvent event(pos, QPointF(widget->mapToGlobal(pos.toPoint())), QPoint(), QPoint(0, delta), Qt::NoButton, modifiers,
                      Qt::NoScrollPhase, false);
    QApplication::sendEvent(widget, &event);
}

/// Mean grey of the view's central quarter.
inline double centreGrey(const QImage& image) {
    double sum = 0;
    int n = 0;
    for (int y = image.height() * 3 / 8; y < image.height() * 5 / 8; ++y)
        for (int x = image.width() * 3 / 8; x < image.width() * 5 / 8; ++x, ++n) sum += qGray(image.pixel(x, y));
    return sum / n;
}

}  // namespace gui

}  // namespace isolab::test
