// isolab: the Qt/VTK desktop application.
//   isolab [PATH | --session FILE] [--screenshot OUT.png | --render OUT.png] [--level L] [--max-memory SIZE] [--version] [--help]

#include <QApplication>
#include <QMessageBox>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>

#include <QVTKOpenGLNativeWidget.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/CommandLine.h"
#include "MainWindow.h"

namespace {

using namespace isolab::app;

constexpr const char* kOpenGlRemedy =
    "Run isolab with LIBGL_ALWAYS_SOFTWARE=1 (Mesa's llvmpipe software renderer), or install the Mesa "
    "OpenGL drivers (Debian: libgl1-mesa-dri) or your GPU vendor's driver.";

bool envSet(const char* name) {
    const char* value = std::getenv(name);
    return value && *value;
}

/// Qt aborts without a display; say so plainly instead. Empty when a display is available.
std::string displayProblem() {
#if defined(__linux__)
    const char* platform = std::getenv("QT_QPA_PLATFORM");
    const std::string p = platform ? platform : "";
    if (p.empty() && !envSet("DISPLAY") && !envSet("WAYLAND_DISPLAY"))
        return "no display (DISPLAY is not set); run on a desktop session or under xvfb-run";
    if (p.rfind("xcb", 0) == 0 && !envSet("DISPLAY")) return "QT_QPA_PLATFORM=xcb but DISPLAY is not set";
#endif
    return {};
}

/// Empty when an OpenGL 3.2 (core) context, what VTK 9 needs, can be created and made current.
QString openGlProblem() {
    QOpenGLContext context;
    context.setFormat(QSurfaceFormat::defaultFormat());
    if (!context.create()) return QStringLiteral("No OpenGL context could be created.");
    QOffscreenSurface surface;
    surface.setFormat(context.format());
    surface.create();
    if (!surface.isValid() || !context.makeCurrent(&surface)) return QStringLiteral("The OpenGL context cannot be used.");
    const QSurfaceFormat format = context.format();
    const auto* renderer = reinterpret_cast<const char*>(context.functions()->glGetString(GL_RENDERER));
    const QString rendererText = renderer ? QString::fromLatin1(renderer) : QStringLiteral("unknown renderer");
    context.doneCurrent();
    if (format.majorVersion() < 3 || (format.majorVersion() == 3 && format.minorVersion() < 2))
        return QStringLiteral("OpenGL %1.%2 (%3) is older than 3.2, which VTK 9 needs.")
            .arg(format.majorVersion())
            .arg(format.minorVersion())
            .arg(rendererText);
    return {};
}

}  // namespace

int main(int argc, char** argv) {
    // --help, --version and usage errors need no display: handled before QApplication exists.
    const std::vector<std::string> args(argv + 1, argv + argc);
    const auto commandLine = parseCommandLine(args);
    if (!commandLine) {
        std::fprintf(stderr, "isolab: %s\nTry 'isolab --help'.\n", commandLine.errorText().c_str());
        return ExitUsage;
    }
    if (commandLine->help) {
        std::fputs(usageText().c_str(), stdout);
        return ExitSuccess;
    }
    if (commandLine->version) {
        std::printf("%s\n", versionText().c_str());
        return ExitSuccess;
    }
    // --render shows no window and needs no OpenGL: without a display it runs on Qt's offscreen platform.
    const bool render = commandLine->render.has_value();
    if (const auto problem = displayProblem(); !problem.empty()) {
        if (!render) {
            std::fprintf(stderr, "isolab: %s\n", problem.c_str());
            return ExitNoDisplay;
        }
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }

    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("Isolab"));
    QApplication::setOrganizationName(QStringLiteral("Isolab"));
    QApplication::setApplicationVersion(QString::fromStdString(versionText()));
    const bool screenshot = commandLine->screenshot.has_value();

    if (const QString problem = render ? QString() : openGlProblem(); !problem.isEmpty()) {
        std::fprintf(stderr, "isolab: %s %s\n", problem.toLocal8Bit().constData(), kOpenGlRemedy);
        if (!screenshot)
            QMessageBox::critical(nullptr, QStringLiteral("Isolab: OpenGL unavailable"),
                                  problem + QStringLiteral("\n\n") + QString::fromLatin1(kOpenGlRemedy));
        return ExitNoDisplay;
    }

    MainWindow window;
    window.resize(kInitialWindowWidth, kInitialWindowHeight);
    window.setLevelOverride(commandLine->level);
    if (commandLine->maxMemoryBytes) window.setMemoryBudget(isolab::volume::MemoryBudget{*commandLine->maxMemoryBytes});
    if (screenshot) window.setScreenshotPath(QString::fromStdString(*commandLine->screenshot));
    if (render) window.setRenderPath(QString::fromStdString(*commandLine->render));
    else window.show();
    if (commandLine->session) {
        // A session is read at once: when it is refused in screenshot or render mode there is no
        // event loop yet for openSession's exit request, so leave here (the reason is on stderr).
        if (!window.openSession(QString::fromStdString(*commandLine->session)) && (screenshot || render)) return ExitInvalidInput;
    } else if (commandLine->path) window.openPath(QString::fromStdString(*commandLine->path));
    else if (screenshot) window.scheduleScreenshot();
    return QApplication::exec();
}
