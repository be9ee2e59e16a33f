#include "MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QProgressBar>
#include <QSaveFile>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <QWindow>

#include <cstdio>

#include "../core/CommandLine.h"
#include "../panels/GeometryReportPanel.h"
#include "../views/SliceView.h"
#include "../views/SurfaceView.h"

namespace isolab::app {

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

void printErr(const QString& text) { std::fprintf(stderr, "isolab: %s\n", text.toLocal8Bit().constData()); }

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    setWindowTitle(QStringLiteral("Isolab"));

    // Menu.
    auto* fileMenu = menuBar()->addMenu(tr("&File"));
    auto* openAction = fileMenu->addAction(tr("&Open…"), this, &MainWindow::openFileDialog);
    openAction->setShortcut(QKeySequence::Open);
    fileMenu->addAction(tr("Open &DICOM folder…"), this, &MainWindow::openDicomDialog)->setShortcut(tr("Ctrl+D"));
    fileMenu->addSeparator();
    auto* quitAction = fileMenu->addAction(tr("&Quit"), qApp, &QApplication::quit);
    quitAction->setShortcut(QKeySequence::Quit);

    // Toolbar: isosurface level.
    auto* toolbar = addToolBar(tr("Isosurface"));
    toolbar->setObjectName(QStringLiteral("IsosurfaceToolbar"));
    toolbar->addWidget(new QLabel(tr(" Iso level "), toolbar));
    m_levelBox = new QDoubleSpinBox(toolbar);
    m_levelBox->setDecimals(3);
    m_levelBox->setRange(-1e9, 1e9);
    m_levelBox->setKeyboardTracking(false);
    m_levelBox->setEnabled(false);
    m_levelBox->setToolTip(tr("Isosurface level in the volume's units (HU for CT)"));
    toolbar->addWidget(m_levelBox);
    auto* extractAction = toolbar->addAction(tr("Extract"), this, [this] {
        if (m_document.hasVolume()) startSurface(m_levelBox->value());
    });
    extractAction->setToolTip(tr("Extract the isosurface at this level"));

    // Central area: warning banner above the 2×2 views.
    auto* central = new QWidget(this);
    auto* column = new QVBoxLayout(central);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    m_banner = new QLabel(central);
    m_banner->setWordWrap(true);
    m_banner->setTextFormat(Qt::PlainText);
    m_banner->setStyleSheet(QStringLiteral(
        "QLabel { background: #ffe680; color: #4a3300; border-bottom: 1px solid #c9a800; padding: 4px 8px; font-weight: bold; }"));
    m_banner->hide();
    column->addWidget(m_banner);

    auto* grid = new QGridLayout();
    grid->setContentsMargins(2, 2, 2, 2);
    grid->setSpacing(2);
    m_sliceViews[0] = new SliceView(volume::SliceAxis::Axial, central);
    m_sliceViews[1] = new SliceView(volume::SliceAxis::Coronal, central);
    m_sliceViews[2] = new SliceView(volume::SliceAxis::Sagittal, central);
    m_surfaceView = new SurfaceView(central);
    grid->addWidget(m_sliceViews[0], 0, 0);
    grid->addWidget(m_sliceViews[1], 0, 1);
    grid->addWidget(m_sliceViews[2], 1, 0);
    grid->addWidget(m_surfaceView, 1, 1);
    for (int i = 0; i < 2; ++i) {
        grid->setRowStretch(i, 1);
        grid->setColumnStretch(i, 1);
    }
    column->addLayout(grid, 1);
    setCentralWidget(central);

    m_reportPanel = new GeometryReportPanel(this);
    addDockWidget(Qt::RightDockWidgetArea, m_reportPanel);
    resizeDocks({m_reportPanel}, {330}, Qt::Horizontal);

    // Status bar: text and progress of the background jobs.
    m_statusText = new QLabel(tr("Ready"), this);
    m_progress = new QProgressBar(this);
    m_progress->setRange(0, 1000);
    m_progress->setMaximumWidth(260);
    m_progress->setTextVisible(true);
    m_progress->hide();
    statusBar()->addWidget(m_statusText, 1);
    statusBar()->addPermanentWidget(m_progress);

    for (auto* job : {&m_loadJob, &m_surfaceJob}) {
        connect(job, &BackgroundJob::started, this, [this](const QString& name) {
            m_statusText->setText(name + QStringLiteral("…"));
            m_progress->setValue(0);
            updateProgress();
        });
        connect(job, &BackgroundJob::progressChanged, this, [this](int permille, const QString& stage) {
            m_progress->setValue(permille);
            m_progress->setFormat(stage + QStringLiteral(" %p%"));
        });
        connect(job, &BackgroundJob::finished, this, &MainWindow::updateProgress);
    }
    connect(&m_loadJob, &BackgroundJob::failed, this, [this](const QString& message) {
        reportError(tr("Cannot open"), message);
        if (m_screenshotPending) QCoreApplication::exit(ExitInvalidInput);
    });
    connect(&m_surfaceJob, &BackgroundJob::failed, this, [this](const QString& message) {
        onSurface(Result<Surface>::failure(message.toStdString()));
    });
}

MainWindow::~MainWindow() = default;

void MainWindow::setScreenshotPath(const QString& path) {
    m_screenshotPath = path;
    m_screenshotPending = !path.isEmpty();
}

void MainWindow::scheduleScreenshot() {
    QTimer::singleShot(0, this, [this] { finishScreenshot(0); });
}

void MainWindow::updateProgress() {
    const bool busy = m_loadJob.isRunning() || m_surfaceJob.isRunning();
    m_progress->setVisible(busy);
    if (!busy && m_statusText->text().endsWith(QStringLiteral("…"))) m_statusText->setText(tr("Ready"));
}

void MainWindow::reportError(const QString& title, const QString& text) {
    if (m_screenshotPending) {
        printErr(text);
    } else {
        m_statusText->setText(text);
        QMessageBox::warning(this, title, text);
    }
}

void MainWindow::openFileDialog() {
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Open volume"), QString(),
        tr("Volumes (*.nii *.nii.gz *.nrrd *.nhdr *.mha *.mhd);;All files (*)"));
    if (!path.isEmpty()) openPath(path);
}

void MainWindow::openDicomDialog() {
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Open DICOM folder"));
    if (!folder.isEmpty()) openPath(folder);
}

void MainWindow::openPath(const QString& pathText) {
    const std::filesystem::path path = pathText.toStdString();
    const QString name = QFileInfo(pathText).fileName();
    m_loadJob.start(tr("Loading %1").arg(name), [this, path](JobContext& job) -> BackgroundJob::Finish {
        auto result = std::make_shared<Result<LoadedData>>(loadVolumeData(path, &job));
        return [this, path, result] { onLoaded(path, *result); };
    });
}

void MainWindow::onLoaded(const std::filesystem::path& path, const Result<LoadedData>& result) {
    if (!result) {
        // The same line isolab-cli prints; the previously open data stays.
        reportError(tr("Cannot open"), QString::fromStdString(result.errorText()));
        if (m_screenshotPending) QCoreApplication::exit(ExitInvalidInput);
        return;
    }
    m_surfaceJob.cancel();  // a surface of the previous volume must not land on this one
    m_document.setVolume(*result);
    setWindowTitle(QStringLiteral("Isolab — %1").arg(m_document.displayName()));
    m_statusText->setText(tr("Loaded %1").arg(QString::fromStdString(path.string())));
    showVolume();

    const auto& defaults = m_document.data().defaults;
    const double level = m_levelOverride.value_or(defaults.isoLevel);
    m_levelBox->setEnabled(true);
    m_levelBox->setValue(level);
    startSurface(level);
}

void MainWindow::showVolume() {
    const auto& loaded = m_document.data();
    for (auto* view : m_sliceViews) view->setVolume(&loaded.loaded.volume, loaded.defaults.window, loaded.defaults.level);
    m_surfaceView->setSurface(nullptr);
    m_reportPanel->setData(&loaded);
    updateBanner();
}

void MainWindow::updateBanner() {
    const QStringList warnings = m_document.hasVolume() ? geometryWarnings(m_document.data()) : QStringList();
    if (warnings.isEmpty()) {
        m_banner->hide();
        return;
    }
    m_banner->setText(QStringLiteral("⚠ Geometry warning%1: %2")
                          .arg(warnings.size() == 1 ? QString() : QStringLiteral("s"), warnings.join(QStringLiteral("; "))));
    m_banner->show();
}

void MainWindow::startSurface(double level) {
    const volume::Volume volume = m_document.volume();  // shares the voxels
    m_surfaceJob.start(tr("Isosurface at %1").arg(level), [this, volume, level](JobContext& job) -> BackgroundJob::Finish {
        auto result = std::make_shared<Result<Surface>>(extractSurface(volume, level, &job));
        return [this, result] { onSurface(*result); };
    });
}

void MainWindow::onSurface(const Result<Surface>& result) {
    if (result) {
        m_document.setSurface(*result);
        m_surfaceView->setSurface(&m_document.surface()->mesh);
        m_statusText->setText(tr("Isosurface at %1: %2 triangles")
                                  .arg(result->level)
                                  .arg(static_cast<qulonglong>(result->mesh.triangleCount())));
    } else {
        m_surfaceView->setSurface(nullptr);
        const QString text = tr("Isosurface: %1").arg(QString::fromStdString(result.errorText()));
        if (m_screenshotPending) printErr(text);
        else m_statusText->setText(text);
    }
    if (m_screenshotPending) QTimer::singleShot(0, this, [this] { finishScreenshot(0); });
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
        place(view->renderWidget(), view->grabImage(), volume::sliceAxisName(view->axis()));
    place(m_surfaceView->renderWidget(), m_surfaceView->grabImage(), "3D");
    painter.end();
    return image;
}

void MainWindow::finishScreenshot(int attempt) {
    if (!m_screenshotPending) return;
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

    QSaveFile file(m_screenshotPath);
    if (!file.open(QIODevice::WriteOnly) || !image.save(&file, "PNG") || !file.commit()) {
        printErr(QStringLiteral("%1: cannot write the screenshot: %2").arg(m_screenshotPath, file.errorString()));
        QCoreApplication::exit(ExitNoDisplay);
        return;
    }
    std::printf("isolab: wrote %s (%dx%d)\n", m_screenshotPath.toLocal8Bit().constData(), image.width(), image.height());
    auto printRect = [this](const char* name, QWidget* widget) {
        const QRect r(widget->mapTo(this, QPoint(0, 0)), widget->size());
        std::printf("isolab: view %s %d %d %d %d\n", name, r.x(), r.y(), r.width(), r.height());
    };
    for (auto* view : m_sliceViews) printRect(volume::sliceAxisName(view->axis()), view->renderWidget());
    printRect("3d", m_surfaceView->renderWidget());
    std::fflush(stdout);
    if (!problem.isEmpty()) {
        printErr(QStringLiteral("screenshot %1 is incomplete: %2").arg(m_screenshotPath, problem));
        QCoreApplication::exit(ExitNoDisplay);
        return;
    }
    QCoreApplication::exit(ExitSuccess);
}

}  // namespace isolab::app
