#pragma once
// One QApplication for every in-process widget test ([.gui]), with settings in a private folder.
#include <catch2/catch.hpp>

#include <QApplication>
#include <QElapsedTimer>
#include <QSettings>
#include <QSurfaceFormat>
#include <QTest>

#include <QVTKOpenGLNativeWidget.h>

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>

#include "gui/MainWindow.h"
#include "gui/PluginPanels.h"
#include "gui/SceneDock.h"
#include "views/SurfaceView.h"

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

/// A shown main window with the plugins loaded from the build (ISOLAB_PLUGIN_PATH, set before the
/// shared plugin host loads) and the plugin panels' error dialogs collected in @c errors.
struct PanelsWindow {
    app::MainWindow window;
    app::PluginPanels* panels = nullptr;
    app::SceneDock* sceneDock = nullptr;
    QStringList errors;
    explicit PanelsWindow(int width = 1400, int height = 900) {
        ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
        guiApplication();
        window.resize(width, height);
        window.show();
        REQUIRE(QTest::qWaitForWindowExposed(&window));
        panels = window.pluginPanels();
        REQUIRE(panels);
        panels->setErrorReporter([this](const QString& title, const QString& text) { errors << title + ": " + text; });
        sceneDock = panels->sceneDock();
        REQUIRE(sceneDock);
    }
};

/// A shown 1200 × 850 main window that has opened @p path and extracted its default surface.
struct OpenWindow {
    app::MainWindow window;
    explicit OpenWindow(const std::filesystem::path& path) {
        guiApplication();
        window.resize(1200, 850);
        window.show();
        REQUIRE(QTest::qWaitForWindowExposed(&window));
        window.openPath(QString::fromStdString(path.string()));
        REQUIRE(waitUntil([&] { return window.document().hasVolume() && !window.loading(); }));
        REQUIRE(waitUntil([&] { return !window.surfaceJobsRunning() && !window.document().surfaces().empty(); }));
        QTest::qWait(50);
    }
};

}  // namespace isolab::test
