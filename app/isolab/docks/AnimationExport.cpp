// File ▸ Export Animation… (AnimationExport.h): the dialog, the checks, and the frame loop.
#include "docks/AnimationExport.h"

#include <QAction>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QImage>
#include <QLineEdit>
#include <QMainWindow>
#include <QProgressDialog>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

#include "docks/PluginPanels.h"
#include "docks/TimelineDock.h"
#include "isolab/geom/AtomicFolder.h"
#include "isolab/geom/PngFile.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/IO.h"
#include "isolab/plugin/Registry.h"
#include "views/SurfaceView.h"

namespace isolab::app {

namespace {

constexpr int kMaxFrames = 100000;  // as the animate verb: a typo in the rate must not fill the disk

std::filesystem::path fsPath(const QString& path) { return std::filesystem::path(path.toStdString()); }

/// Every extension the loaded video exporters take, "(.mp4, .mkv, ...)" style.
QString knownExtensions(const plugin::Registry& registry) {
    QStringList all;
    for (const auto& exporter : registry.videoExporters())
        for (const auto& e : exporter.extensions) all << QString::fromStdString(e);
    return all.join(", ");
}

/// The dialog's fields; OK gives the settings as typed (run() checks them).
std::optional<AnimationExportSettings> askSettings(QWidget* parent, const AnimationExportSettings& defaults, const QString& videoFilter) {
    QDialog dialog(parent);
    dialog.setWindowTitle(QObject::tr("Export Animation"));
    dialog.setObjectName("animationExportDialog");
    auto* form = new QFormLayout(&dialog);
    const auto seconds = [&](double value, const char* name) {
        auto* box = new QDoubleSpinBox(&dialog);
        box->setObjectName(name);
        box->setRange(-1e6, 1e6);
        box->setDecimals(3);
        box->setSuffix(" s");
        box->setValue(value);
        return box;
    };
    auto* start = seconds(defaults.startS, "exportStart");
    auto* end = seconds(defaults.endS, "exportEnd");
    auto* fps = new QDoubleSpinBox(&dialog);
    fps->setObjectName("exportFps");
    fps->setRange(0, 240);
    fps->setDecimals(2);
    fps->setValue(defaults.framesPerSecond);
    auto* width = new QSpinBox(&dialog);
    auto* height = new QSpinBox(&dialog);
    for (QSpinBox* box : {width, height}) {
        box->setRange(1, 8192);
        box->setSuffix(" px");
    }
    width->setObjectName("exportWidth");
    height->setObjectName("exportHeight");
    width->setValue(defaults.size.width());
    height->setValue(defaults.size.height());
    auto* sizeRow = new QHBoxLayout;
    sizeRow->addWidget(width);
    sizeRow->addWidget(height);
    const auto pathRow = [&](const QString& value, bool folder) {
        auto* row = new QHBoxLayout;
        auto* edit = new QLineEdit(value, &dialog);
        edit->setObjectName(folder ? "exportFolder" : "exportVideo");
        auto* browse = new QPushButton(QObject::tr("Browse…"), &dialog);
        row->addWidget(edit, 1);
        row->addWidget(browse);
        QObject::connect(browse, &QPushButton::clicked, &dialog, [&dialog, edit, folder, videoFilter] {
            const QString chosen = folder ? QFileDialog::getExistingDirectory(&dialog, QObject::tr("PNG frames folder"), edit->text())
                                          : QFileDialog::getSaveFileName(&dialog, QObject::tr("Video file"), edit->text(), videoFilter);
            if (!chosen.isEmpty()) edit->setText(chosen);
        });
        return std::pair{row, edit};
    };
    auto [videoRow, video] = pathRow(defaults.videoPath, false);
    auto [folderRow, folder] = pathRow(defaults.sequenceFolder, true);
    video->setPlaceholderText(QObject::tr("none"));
    folder->setPlaceholderText(QObject::tr("none"));
    form->addRow(QObject::tr("From"), start);
    form->addRow(QObject::tr("To"), end);
    form->addRow(QObject::tr("Frames per second"), fps);
    form->addRow(QObject::tr("Size (width, height)"), sizeRow);
    form->addRow(QObject::tr("Video file"), videoRow);
    form->addRow(QObject::tr("PNG frames folder"), folderRow);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
    buttons->button(QDialogButtonBox::Ok)->setText(QObject::tr("Export"));
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    form->addRow(buttons);
    if (dialog.exec() != QDialog::Accepted) return std::nullopt;
    AnimationExportSettings s = defaults;
    s.startS = start->value();
    s.endS = end->value();
    s.framesPerSecond = fps->value();
    s.size = QSize(width->value(), height->value());
    s.videoPath = video->text().trimmed();
    s.sequenceFolder = folder->text().trimmed();
    return s;
}

/// @p image (RGBA8888, opaque) as the plugin API's frame.
plugin::RenderedImage renderedImage(const QImage& image) {
    plugin::RenderedImage out;
    out.width = image.width();
    out.height = image.height();
    const std::size_t row = static_cast<std::size_t>(out.width) * 4;
    out.rgba.resize(row * static_cast<std::size_t>(out.height));
    for (int y = 0; y < out.height; ++y) std::memcpy(out.rgba.data() + row * static_cast<std::size_t>(y), image.constScanLine(y), row);
    return out;
}

}  // namespace

int animationFrameCount(const AnimationExportSettings& s) {
    const double span = (s.endS - s.startS) * s.framesPerSecond;
    if (!(span >= 0) || span > kMaxFrames) return span > kMaxFrames ? kMaxFrames + 1 : 0;
    return static_cast<int>(std::floor(span + 1e-9)) + 1;
}

AnimationExport::AnimationExport(PluginPanels& panels, SurfaceView& view, QWidget* parent)
    : QObject(parent), m_panels(panels), m_view(view), m_parent(parent) {
    m_action = new QAction(tr("Export &Animation…"), this);
    m_action->setObjectName("exportAnimation");
    m_action->setToolTip(tr("Write the 3-D view at every frame of the Timeline's range as a video and/or numbered PNG files"));
    connect(m_action, &QAction::triggered, this, &AnimationExport::openDialog);
}

AnimationExport::~AnimationExport() = default;

AnimationExportSettings AnimationExport::defaults() const {
    AnimationExportSettings s;
    if (const TimelineDock* timeline = m_panels.timeline()) {
        s.startS = timeline->startTime();
        s.endS = timeline->endTime();
    }
    // The framebuffer's pixels (physical), even so that the default suits a 4:2:0 video.
    const QWidget* widget = m_view.renderWidget();
    const double ratio = widget->devicePixelRatioF();
    const int w = static_cast<int>(std::lround(widget->width() * ratio)), h = static_cast<int>(std::lround(widget->height() * ratio));
    s.size = QSize(std::max(2, w - w % 2), std::max(2, h - h % 2));
    s.videoPath = m_lastVideo;
    s.sequenceFolder = m_lastFolder;
    return s;
}

Status checkAnimationExport(const AnimationExportSettings& s, const plugin::Registry& registry, double timelineStartS, double timelineEndS) {
    const auto tr = [](const char* text) { return QObject::tr(text); };
    std::vector<Diagnostic> problems;
    const auto problem = [&](const QString& message, const QString& where = {}) {
        problems.push_back({Severity::Error, message.toStdString(), where.toStdString()});
    };
    if (!(s.framesPerSecond > 0) || !std::isfinite(s.framesPerSecond))
        problem(tr("the frame rate must be above 0 frames per second, not %1").arg(s.framesPerSecond));
    if (!(s.endS > s.startS)) problem(tr("the end (%1 s) must come after the start (%2 s)").arg(s.endS).arg(s.startS));
    else if (s.framesPerSecond > 0 && animationFrameCount(s) > kMaxFrames)
        problem(tr("%1 frames is more than %2: shorten the span or lower the rate").arg(animationFrameCount(s)).arg(kMaxFrames));
    // The Timeline clamps the time to its range: frames outside it would all show its ends.
    if (s.endS > s.startS && (s.startS < timelineStartS - 1e-9 || s.endS > timelineEndS + 1e-9))
        problem(tr("%1 to %2 s lies outside the Timeline's range (%3 to %4 s): widen the range in the Timeline dock")
                    .arg(s.startS).arg(s.endS).arg(timelineStartS).arg(timelineEndS));
    if (s.size.width() <= 0 || s.size.height() <= 0) problem(tr("the frames need a positive width and height"));
    if (s.videoPath.isEmpty() && s.sequenceFolder.isEmpty()) problem(tr("choose a video file or a folder for the PNG frames (or both)"));
    if (!s.videoPath.isEmpty()) {
        if (registry.videoExporters().empty())
            problem(tr("no video exporter is loaded (the animation plugin provides one): export PNG frames instead"), s.videoPath);
        else if (!registry.videoExporterFor(fsPath(s.videoPath)))
            problem(tr("no loaded video exporter writes '%1' files (%2)")
                        .arg(QString::fromStdString(plugin::lowerExtension(fsPath(s.videoPath))), knownExtensions(registry)),
                    s.videoPath);
        if (s.size.width() % 2 || s.size.height() % 2)
            problem(tr("a video needs an even width and height (4:2:0 colour), not %1 x %2").arg(s.size.width()).arg(s.size.height()), s.videoPath);
    }
    if (!problems.empty()) return Status::failure(std::move(problems));
    return Ok{};
}

Status AnimationExport::check(const AnimationExportSettings& s) const {
    const TimelineDock* timeline = m_panels.timeline();
    return checkAnimationExport(s, m_panels.registry(), timeline ? timeline->startTime() : -1e300, timeline ? timeline->endTime() : 1e300);
}

QImage AnimationExport::frame(QSize size) const {
    QImage image = m_view.grabImage().convertToFormat(QImage::Format_RGBA8888);
    const QSize extra = image.size() - size;
    if (extra.width() >= 0 && extra.height() >= 0 && extra.width() <= 1 && extra.height() <= 1) {
        // The default size, the view's rounded down to even: drop the odd column or row rather
        // than resample every pixel.
        image = image.copy(0, 0, size.width(), size.height());
    } else if (image.size() != size) {
        // Cover and crop: the picture keeps its proportions and the view's gradient fills the frame.
        image = image.scaled(size, Qt::KeepAspectRatioByExpanding, Qt::SmoothTransformation);
        image = image.copy((image.width() - size.width()) / 2, (image.height() - size.height()) / 2, size.width(), size.height());
    }
    // Opaque: the framebuffer's alpha is OpenGL's, not a cut-out, and PNG viewers would show it.
    for (int y = 0; y < image.height(); ++y) {
        uchar* row = image.scanLine(y);
        for (int x = 0; x < image.width(); ++x) row[4 * x + 3] = 255;
    }
    return image;
}

Status AnimationExport::run(const AnimationExportSettings& s) {
    if (auto ok = check(s); !ok) return ok;
    if (!m_view.renderWidget()->isVisible())
        return Status::failure(tr("the 3-D view is not shown: pick a layout that shows it (View) and export again").toStdString());
    const int count = animationFrameCount(s);
    // Open every output before the first frame, so that an unwritable place fails at once.
    plugin::Context context;
    std::unique_ptr<plugin::VideoSink> video;
    if (!s.videoPath.isEmpty()) {
        const plugin::VideoExporter* exporter = m_panels.registry().videoExporterFor(fsPath(s.videoPath));
        const plugin::VideoFormat format{.width = s.size.width(), .height = s.size.height(), .framesPerSecond = s.framesPerSecond, .quality = s.quality};
        auto opened = exporter->open(fsPath(s.videoPath), format, context);
        if (!opened) return Status::failureFrom(opened);
        video = std::move(*opened);
    }
    std::optional<AtomicFolder> folder;
    if (!s.sequenceFolder.isEmpty()) {
        folder.emplace(fsPath(s.sequenceFolder));
        if (auto ok = folder->open(); !ok) return ok;
    }

    const double previousTime = m_panels.time();
    QProgressDialog progress(tr("Exporting the 3-D view…"), tr("Cancel"), 0, count, m_parent);
    progress.setWindowTitle(tr("Export Animation"));
    progress.setWindowModality(Qt::WindowModal);  // setValue() then keeps the window painting and Cancel live
    progress.setMinimumDuration(0);
    progress.setAutoReset(false);  // a reset would clear a Cancel pressed during the last frame
    progress.setAutoClose(false);
    m_progress = &progress;
    const auto cancelled = [] { return Status::failure(std::vector<Diagnostic>{plugin::cancelledDiagnostic("export animation")}); };
    const auto finish = [&](Status status) {
        m_progress = nullptr;
        m_panels.setTime(previousTime);
        return status;
    };
    for (int k = 0; k < count; ++k) {
        if (progress.wasCanceled()) return finish(cancelled());
        progress.setLabelText(tr("Frame %1 of %2").arg(k + 1).arg(count));
        m_panels.setTime(s.startS + static_cast<double>(k) / s.framesPerSecond);
        const QImage image = frame(s.size);
        const plugin::RenderedImage rgba = renderedImage(image);
        if (video)
            if (auto ok = video->addFrame(rgba); !ok) return finish(ok);
        if (folder) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%04d.png", k);
            const geom::PngImage png{.width = rgba.width, .height = rgba.height, .channels = 4, .pixels = rgba.rgba};
            if (auto ok = geom::writePng(png, folder->temporaryPath() / name); !ok) return finish(ok);
        }
        progress.setValue(k + 1);
        if (m_observer) m_observer(k);
    }
    if (progress.wasCanceled()) return finish(cancelled());
    if (video)
        if (auto ok = video->finish(); !ok) return finish(ok);
    if (folder)
        if (auto ok = folder->commit(); !ok) return finish(ok);
    return finish(Ok{});
}

void AnimationExport::openDialog() {
    const plugin::Registry& registry = m_panels.registry();
    QStringList patterns;
    for (const auto& exporter : registry.videoExporters())
        for (const auto& e : exporter.extensions) patterns << "*" + QString::fromStdString(e);
    const QString filter = patterns.isEmpty() ? QString() : tr("Videos (%1)").arg(patterns.join(' '));
    const auto settings = askSettings(m_parent, defaults(), filter);
    if (!settings) return;
    m_lastVideo = settings->videoPath;
    m_lastFolder = settings->sequenceFolder;
    const Status done = run(*settings);
    QString text;
    for (const auto& d : done.diagnostics()) text += QString::fromStdString(d.text()) + "\n";
    if (!done) {
        m_panels.showError(tr("Export Animation"), text.trimmed());
        return;
    }
    if (auto* window = qobject_cast<QMainWindow*>(m_parent))
        window->statusBar()->showMessage(tr("Exported %1 frames of the 3-D view").arg(animationFrameCount(*settings)), 10000);
}

}  // namespace isolab::app
