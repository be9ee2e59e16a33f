// MainWindow: screenshots of a view or the whole window, and the --screenshot and --render modes that save one and exit.
#include "MainWindow.h"

#include <QCoreApplication>
#include <QFileDialog>
#include <QPainter>
#include <QSaveFile>
#include <QTimer>
#include <QWindow>

#include <cstdio>

#include "core/CommandLine.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"
#include "MainWindowDetail.h"
#include "docks/RenderDock.h"

namespace isolab::app {

using detail::printErr;

namespace {

/// Fraction of pixels that are not (nearly) black.
double litFraction(const QImage& image) {
    if (image.isNull() || image.width() == 0 || image.height() == 0) return 0;
    const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
    qint64 lit = 0;
    for (int y = 0; y < rgb.height(); ++y) {
        const auto* line = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
        for (int x = 0; x < rgb.width(); ++x)
            if (qRed(line[x]) > 8 || qGreen(line[x]) > 8 || qBlue(line[x]) > 8) ++lit;
    }
    return double(lit) / (double(rgb.width()) * rgb.height());
}

Status savePng(const QImage& image, const QString& path) {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly) || !image.save(&file, "PNG") || !file.commit())
        return Status::failure("cannot write the image: " + file.errorString().toStdString(), path.toStdString());
    return Ok{};
}

}  // namespace

void MainWindow::setScreenshotPath(const QString& path) {
    m_screenshotPath = path;
    m_screenshotPending = !path.isEmpty();
}

void MainWindow::setRenderPath(const QString& path) {
    m_renderPath = path;
    m_screenshotPending = !path.isEmpty();
}

void MainWindow::finishRenderOutput() {
    m_screenshotPending = false;
    if (!m_renderDock->hasRenderer()) {
        printErr(tr("--render: no scene renderer is loaded (the ray tracer plugin provides one; isolab-cli plugins lists the plugins found)"));
        QCoreApplication::exit(ExitNoDisplay);
        return;
    }
    connect(m_renderDock, &RenderDock::renderFinished, this, [this](bool ok) {
        if (m_renderPath.isEmpty()) return;
        const QString path = m_renderPath;
        m_renderPath.clear();
        if (!ok) {
            printErr(QStringLiteral("--render: %1").arg(m_renderDock->statusText()));
            QCoreApplication::exit(ExitNoDisplay);
            return;
        }
        if (const auto status = m_renderDock->saveImage(path); !status) {
            printErr(QString::fromStdString(status.errorText()));
            QCoreApplication::exit(ExitNoDisplay);
            return;
        }
        const QImage& image = m_renderDock->image();
        std::printf("isolab: wrote %s (%dx%d) in %.2f s, %llu rays\n", path.toLocal8Bit().constData(), image.width(), image.height(),
                    m_renderDock->lastSeconds(), static_cast<unsigned long long>(m_renderDock->lastRays()));
        std::fflush(stdout);
        // As a screenshot whose view stays black: an image with nothing in it is a failure.
        bool hit = false;
        for (int y = 0; y < image.height() && !hit; ++y)
            for (int x = 0; x < image.width() && !hit; ++x) hit = qAlpha(image.pixel(x, y)) != 0;
        if (!hit) {
            printErr(tr("--render: %1 shows nothing (no surface was extracted, or it is outside the view)").arg(path));
            QCoreApplication::exit(ExitNoDisplay);
            return;
        }
        QCoreApplication::exit(ExitSuccess);
    });
    m_renderDock->setRenderSize(kRenderImageWidth, kRenderImageHeight);
    m_renderDock->setSamplesPerAxis(kRenderSamplesPerAxis);
    m_renderDock->startRender();  // a refusal comes back as renderFinished(false)
}

void MainWindow::scheduleScreenshot() {
    QTimer::singleShot(0, this, [this] { finishScreenshot(0); });
}

Status MainWindow::saveViewScreenshot(int view, const QString& path) {
    QImage image = view < 3 ? m_sliceViews[static_cast<std::size_t>(std::max(0, view))]->grabImage() : m_surfaceView->grabImage();
    if (image.isNull()) return Status::failure("the view has no image", path.toStdString());
    return savePng(image.convertToFormat(QImage::Format_RGB32), path);
}

void MainWindow::viewScreenshotDialog() {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save view screenshot"), QStringLiteral("view.png"), tr("PNG (*.png)"));
    if (path.isEmpty()) return;
    const auto status = saveViewScreenshot(m_currentView, path);
    if (!status) reportError(tr("Screenshot failed"), QString::fromStdString(status.errorText()));
}

QImage MainWindow::captureWindow(QString* problem) {
    QImage image = grab().toImage().convertToFormat(QImage::Format_RGB32);
    QPainter painter(&image);
    auto place = [&](QWidget* widget, const QImage& pixels, const char* name) {
        const QRect rect(widget->mapTo(this, QPoint(0, 0)), widget->size());
        painter.drawImage(rect, pixels);
        if (problem && litFraction(pixels) <= 0.0005)
            *problem += QStringLiteral("%1 view is black; ").arg(QString::fromUtf8(name));
    };
    for (auto* view : m_sliceViews)
        if (view->isVisible()) place(view->renderWidget(), view->grabImage(), volume::sliceAxisName(view->axis()));
    if (m_surfaceView->isVisible()) place(m_surfaceView->renderWidget(), m_surfaceView->grabImage(), "3D");
    painter.end();
    return image;
}

void MainWindow::maybeFinishScreenshot() {
    if (m_screenshotPending && m_loadFinished && !m_loadJob.isRunning() && !surfaceJobsRunning())
        QTimer::singleShot(0, this, [this] { finishScreenshot(0); });
}

void MainWindow::finishScreenshot(int attempt) {
    if (!m_screenshotPending) return;
    if (!m_renderPath.isEmpty()) {
        finishRenderOutput();
        return;
    }
    // The views must be on screen (exposed) before their framebuffers mean anything.
    if ((!windowHandle() || !windowHandle()->isExposed()) && attempt < 50) {
        QTimer::singleShot(100, this, [this, attempt] { finishScreenshot(attempt + 1); });
        return;
    }
    QString problem;
    const QImage image = captureWindow(&problem);
    if (!problem.isEmpty() && attempt < 3) {
        QTimer::singleShot(250, this, [this, attempt] { finishScreenshot(attempt + 1); });
        return;
    }
    m_screenshotPending = false;

    if (const auto status = savePng(image, m_screenshotPath); !status) {
        printErr(QString::fromStdString(status.errorText()));
        QCoreApplication::exit(ExitNoDisplay);
        return;
    }
    std::printf("isolab: wrote %s (%dx%d)\n", m_screenshotPath.toLocal8Bit().constData(), image.width(), image.height());
    std::printf("isolab: title %s\n", windowTitle().toUtf8().constData());
    for (auto* view : m_sliceViews)
        std::printf("isolab: overlay %s %s\n", volume::sliceAxisName(view->axis()), view->infoText().replace('\n', QStringLiteral(" | ")).toUtf8().constData());
    auto printRect = [this](const char* name, QWidget* widget) {
        if (!widget->isVisible()) return;
        const QRect r(widget->mapTo(this, QPoint(0, 0)), widget->size());
        std::printf("isolab: view %s %d %d %d %d\n", name, r.x(), r.y(), r.width(), r.height());
    };
    for (auto* view : m_sliceViews) printRect(volume::sliceAxisName(view->axis()), view->renderWidget());
    printRect("3d", m_surfaceView->renderWidget());
    for (const auto& layer : m_document.surfaces())
        std::printf("isolab: surface %g %zu\n", layer.level, layer.mesh ? layer.mesh->triangleCount() : std::size_t(0));
    std::fflush(stdout);
    if (!problem.isEmpty()) {
        printErr(QStringLiteral("screenshot %1 is incomplete: %2").arg(m_screenshotPath, problem));
        QCoreApplication::exit(ExitNoDisplay);
        return;
    }
    QCoreApplication::exit(ExitSuccess);
}

}  // namespace isolab::app
