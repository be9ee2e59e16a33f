#include "RenderDock.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSaveFile>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/Document.h"
#include "core/SceneDocument.h"
#include "PluginPanels.h"
#include "views/SurfaceView.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"

namespace isolab::app {

using namespace plugin;

namespace {

/// The 3-D view's colours are display (sRGB) values; the renderer's materials are linear RGB.
Vec3 linearFromSrgb(const std::array<double, 3>& c) { return {linearFromDisplay(c[0]), linearFromDisplay(c[1]), linearFromDisplay(c[2])}; }

// The 3-D view's background (SurfaceView: 0.08, 0.09, 0.12 at the bottom).
constexpr std::array<double, 3> kViewBackground{0.08, 0.09, 0.12};

QString diagnosticsText(const std::vector<Diagnostic>& diagnostics) {
    QStringList lines;
    for (const auto& d : diagnostics) lines << QString::fromStdString(d.text());
    return lines.join(QStringLiteral("; "));
}

}  // namespace

Result<Scene> assembleRenderScene(const Scene& document) {
    Scene scene = document.detachedCopy();  // without the document's observers
    // Models without a material (their own or an ancestor's) get the colour the 3-D view draws
    // them in, so both pictures agree; parents first, so a CSG node's operands follow it. The
    // isosurface layers have their own materials (SceneDocument.h).
    const auto hasMaterial = [&scene](NodeId id) {
        for (; id != kNoNode; id = scene.node(id).parent)
            if (scene.node(id).property("material")) return true;
        return false;
    };
    for (NodeId id : scene.nodeIds()) {
        const Node& node = scene.node(id);
        if (!node.mesh) continue;
        if (node.mesh->triangles.empty()) {  // an isosurface level outside the data: nothing to draw
            if (auto ok = scene.setProperty(id, "visible", Value(false)); !ok) return Result<Scene>::failureFrom(ok);
            continue;
        }
        if (hasMaterial(id)) continue;
        NodeTree material = singleNode("material", node.name + " colour", {{"diffuse", linearFromSrgb(modelColour(id))}});
        scene.assignIds(material);
        const NodeId materialId = material.nodes[0].id;
        if (auto ok = scene.insertTree(std::move(material), scene.rootId()); !ok) return Result<Scene>::failureFrom(ok);
        if (auto ok = scene.setProperty(id, "material", Value(NodeRef{materialId})); !ok) return Result<Scene>::failureFrom(ok);
    }
    return scene;
}

RenderView renderViewFromCamera(const CameraState& camera) {
    RenderView view;
    view.position = {camera.position.x, camera.position.y, camera.position.z};
    view.target = {camera.focalPoint.x, camera.focalPoint.y, camera.focalPoint.z};
    view.up = {camera.viewUp.x, camera.viewUp.y, camera.viewUp.z};
    view.verticalFovDegrees = camera.viewAngleDegrees;
    return view;
}

QImage imageFromRender(const RenderedImage& image) {
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() < std::size_t(image.width) * std::size_t(image.height) * 4) return {};
    return QImage(image.rgba.data(), image.width, image.height, image.width * 4, QImage::Format_RGBA8888).copy();
}

/// The image, scaled to fit with its aspect kept, over the 3-D view's background colour.
class RenderDock::Preview : public QWidget {
public:
    explicit Preview(QWidget* parent) : QWidget(parent) {
        setMinimumSize(160, 120);
        setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    }
    void setImage(const QImage* image) {
        m_image = image;
        update();
    }
    /// Where the image is drawn, in widget pixels.
    QRect imageRect() const {
        if (!m_image || m_image->isNull()) return {};
        QSize size = m_image->size();
        size.scale(this->size(), Qt::KeepAspectRatio);
        return QRect(QPoint((width() - size.width()) / 2, (height() - size.height()) / 2), size);
    }

protected:
    void paintEvent(QPaintEvent*) override {
        QPainter painter(this);
        const QColor background = QColor::fromRgbF(kViewBackground[0], kViewBackground[1], kViewBackground[2]);
        painter.fillRect(rect(), palette().window());
        if (!m_image || m_image->isNull()) {
            painter.setPen(palette().color(QPalette::Mid));
            painter.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, tr("No render yet: Render (Ctrl+R) ray traces the 3-D view"));
            return;
        }
        const QRect target = imageRect();
        painter.fillRect(target, background);
        painter.setRenderHint(QPainter::SmoothPixmapTransform, target.size() != m_image->size());
        painter.drawImage(target, *m_image);
    }

private:
    const QImage* m_image = nullptr;
};

RenderDock::RenderDock(Document& document, SurfaceView* view, const Registry& registry, QWidget* parent)
    : QDockWidget(tr("Render"), parent), m_document(document), m_view(view), m_registry(registry) {
    setObjectName(QStringLiteral("renderDock"));
    auto* body = new QWidget(this);
    auto* column = new QVBoxLayout(body);
    column->setContentsMargins(4, 4, 4, 4);

    // Compact controls (three rows and the status line), so that the preview beside the 3-D view
    // keeps most of its height.
    auto* top = new QHBoxLayout();
    m_rendererBox = new QComboBox(body);
    m_rendererBox->setObjectName(QStringLiteral("renderer"));
    m_rendererBox->setToolTip(tr("The scene renderer (from the loaded plugins)"));
    m_antialias = new QComboBox(body);
    m_antialias->setObjectName(QStringLiteral("antialias"));
    for (int n = 1; n <= 4; ++n) m_antialias->addItem(tr("AA %1×%1").arg(n), n);
    m_antialias->setToolTip(tr("Antialiasing: N×N stratified rays per pixel"));
    top->addWidget(m_rendererBox, 1);
    top->addWidget(m_antialias);
    column->addLayout(top);

    auto* sizeRow = new QHBoxLayout();
    m_matchView = new QCheckBox(tr("3-D view's size"), body);
    m_matchView->setObjectName(QStringLiteral("matchView"));
    m_matchView->setChecked(true);
    m_matchView->setToolTip(tr("Render at the 3-D view's pixel size (same aspect, pixel for pixel)"));
    m_width = new QSpinBox(body);
    m_height = new QSpinBox(body);
    for (auto* box : {m_width, m_height}) {
        box->setRange(16, 8192);
        box->setSuffix(QStringLiteral(" px"));
    }
    m_width->setObjectName(QStringLiteral("renderWidth"));
    m_height->setObjectName(QStringLiteral("renderHeight"));
    m_width->setValue(640);
    m_height->setValue(480);
    sizeRow->addWidget(m_matchView);
    sizeRow->addWidget(m_width, 1);
    sizeRow->addWidget(new QLabel(QStringLiteral("×"), body));
    sizeRow->addWidget(m_height, 1);
    column->addLayout(sizeRow);

    auto* buttons = new QHBoxLayout();
    m_renderButton = new QPushButton(tr("Render"), body);
    m_renderButton->setObjectName(QStringLiteral("render"));
    m_cancelButton = new QPushButton(tr("Cancel"), body);
    m_cancelButton->setObjectName(QStringLiteral("cancelRender"));
    m_cancelButton->setEnabled(false);
    m_saveButton = new QPushButton(tr("Save PNG…"), body);
    m_saveButton->setObjectName(QStringLiteral("saveRender"));
    m_saveButton->setEnabled(false);
    m_progress = new QProgressBar(body);
    m_progress->setRange(0, 1000);
    m_progress->setValue(0);
    m_progress->setTextVisible(true);
    buttons->addWidget(m_renderButton);
    buttons->addWidget(m_cancelButton);
    buttons->addWidget(m_saveButton);
    buttons->addWidget(m_progress, 1);
    column->addLayout(buttons);
    m_status = new QLabel(body);
    m_status->setObjectName(QStringLiteral("renderStatus"));
    m_status->setWordWrap(true);
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    column->addWidget(m_status);

    m_previewWidget = new Preview(body);
    m_previewWidget->setImage(&m_preview);
    column->addWidget(m_previewWidget, 1);
    setWidget(body);

    m_renderAction = new QAction(tr("&Ray trace view"), this);
    m_renderAction->setShortcut(QKeySequence(QStringLiteral("Ctrl+R")));
    m_renderAction->setToolTip(tr("Render the current scene with the ray tracer from the 3-D view's camera"));
    connect(m_renderAction, &QAction::triggered, this, [this] {
        show();
        raise();
        startRender();
    });
    m_cancelAction = new QAction(tr("&Cancel render"), this);
    m_cancelAction->setEnabled(false);
    m_cancelAction->setShortcut(QKeySequence(Qt::Key_Escape));
    m_cancelAction->setShortcutContext(Qt::WidgetWithChildrenShortcut);  // Esc only while the dock has the focus
    addAction(m_cancelAction);
    connect(m_cancelAction, &QAction::triggered, this, &RenderDock::cancelRender);

    m_exportAction = new QAction(tr("&Export scene…"), this);
    m_exportAction->setToolTip(tr("Save the scene a render draws, with the 3-D view's camera, for isolab-cli render and isolab-view"));
    connect(m_exportAction, &QAction::triggered, this, &RenderDock::exportDialog);

    connect(m_renderButton, &QPushButton::clicked, this, &RenderDock::startRender);
    connect(m_cancelButton, &QPushButton::clicked, this, &RenderDock::cancelRender);
    connect(m_saveButton, &QPushButton::clicked, this, &RenderDock::saveDialog);
    connect(m_matchView, &QCheckBox::toggled, this, &RenderDock::updateSizeControls);
    connect(&m_job, &BackgroundJob::failed, this, [this](const QString& message) {
        m_context.reset();
        setBusy(false);
        m_preview = m_image;
        m_previewWidget->update();
        setStatus(tr("The render failed: %1").arg(message), true);
        emit renderFinished(false);
    });

    refreshRenderers();
    updateSizeControls();
}

RenderDock::~RenderDock() {
    if (m_context) m_context->cancel();
}

void RenderDock::refreshRenderers() {
    const std::string current = rendererId();
    m_rendererBox->clear();
    for (const auto& renderer : m_registry.sceneRenderers())
        m_rendererBox->addItem(QString::fromStdString(renderer.label.empty() ? renderer.id : renderer.label), QString::fromStdString(renderer.id));
    const bool any = m_rendererBox->count() > 0;
    // The ray tracer first (plugins load in name order, so another renderer may come before it).
    setRenderer(current.empty() ? std::string("raytracer.whitted") : current);
    m_rendererBox->setEnabled(any);
    m_renderButton->setEnabled(any);
    m_renderAction->setEnabled(any);
    if (!any) {
        const QString why = tr("No loaded plugin offers a scene renderer: the ray tracer plugin (raytracer) provides one "
                               "(Help > Plugins lists what is loaded; ISOLAB_PLUGIN_PATH adds folders).");
        m_rendererBox->addItem(tr("none loaded"));
        m_rendererBox->setToolTip(why);
        m_renderButton->setToolTip(why);
        setStatus(why, true);
    } else {
        setStatus(tr("Ready: renders the 3-D view's scene from its camera"));
    }
}

bool RenderDock::hasRenderer() const { return !m_registry.sceneRenderers().empty(); }

bool RenderDock::setRenderer(const std::string& id) {
    const int index = m_rendererBox->findData(QString::fromStdString(id));
    if (index < 0) return false;
    m_rendererBox->setCurrentIndex(index);
    return true;
}

std::string RenderDock::rendererId() const { return m_rendererBox->currentData().toString().toStdString(); }

void RenderDock::setMatchViewSize(bool match) {
    m_matchView->setChecked(match);
    updateSizeControls();
}

bool RenderDock::matchViewSize() const { return m_matchView->isChecked(); }

void RenderDock::setRenderSize(int width, int height) {
    m_matchView->setChecked(false);
    m_width->setValue(width);
    m_height->setValue(height);
}

QSize RenderDock::renderSize() const {
    if (!m_matchView->isChecked() || !m_view) return {m_width->value(), m_height->value()};
    const QWidget* widget = m_view->renderWidget();
    const double ratio = widget->devicePixelRatioF();
    return {std::clamp(static_cast<int>(std::lround(widget->width() * ratio)), 16, 8192),
            std::clamp(static_cast<int>(std::lround(widget->height() * ratio)), 16, 8192)};
}

void RenderDock::updateSizeControls() {
    const bool match = m_matchView->isChecked();
    m_width->setEnabled(!match && !rendering());
    m_height->setEnabled(!match && !rendering());
    if (match) {
        const QSize size = renderSize();
        m_width->setValue(size.width());
        m_height->setValue(size.height());
    }
}

void RenderDock::setSamplesPerAxis(int n) { m_antialias->setCurrentIndex(std::clamp(n, 1, 4) - 1); }

int RenderDock::samplesPerAxis() const { return m_antialias->currentData().toInt(); }

RenderRequest RenderDock::currentRequest() const {
    RenderRequest request;
    const QSize size = renderSize();
    request.width = size.width();
    request.height = size.height();
    request.samplesPerAxis = samplesPerAxis();
    request.view = m_view ? std::optional<RenderView>(renderViewFromCamera(m_view->camera())) : std::nullopt;
    request.background = linearFromSrgb(kViewBackground);
    request.headlightWhenUnlit = true;  // as VTK's light that follows the camera
    request.time = m_time;
    return request;
}

Result<Scene> RenderDock::currentScene() const { return assembleRenderScene(m_document.scene()); }

QString RenderDock::statusText() const { return m_status->text(); }

void RenderDock::setStatus(const QString& text, bool error) {
    m_status->setText(text);
    m_status->setStyleSheet(error ? QStringLiteral("QLabel { color: #c0392b; }") : QString());
}

void RenderDock::setBusy(bool busy) {
    m_renderButton->setText(busy ? tr("Restart") : tr("Render"));
    m_cancelButton->setEnabled(busy);
    m_cancelAction->setEnabled(busy);
    m_saveButton->setEnabled(!busy && !m_image.isNull());
    m_rendererBox->setEnabled(!busy && hasRenderer());
    m_matchView->setEnabled(!busy);
    m_antialias->setEnabled(!busy);
    updateSizeControls();
    if (!busy) m_progress->setValue(m_progress->value() == 1000 ? 1000 : 0);
}

bool RenderDock::startRender() {
    if (rendering()) cancelRender();
    const SceneRenderer* renderer = m_registry.sceneRenderer(rendererId());
    if (!renderer || !renderer->render) {
        setStatus(hasRenderer() ? tr("Pick a renderer") : tr("No scene renderer is loaded: the ray tracer plugin provides one"), true);
        emit renderFinished(false);
        return false;
    }
    updateSizeControls();
    auto sceneResult = currentScene();
    if (!sceneResult) {
        setStatus(tr("The scene cannot be rendered: %1").arg(diagnosticsText(sceneResult.diagnostics())), true);
        emit renderFinished(false);
        return false;
    }
    auto scene = std::make_shared<const Scene>(std::move(*sceneResult));
    const RenderRequest request = currentRequest();
    const quint64 generation = ++m_generation;

    // The preview starts empty at the new size; tiles fill it as they finish.
    m_preview = QImage(request.width, request.height, QImage::Format_RGBA8888);
    m_preview.fill(Qt::transparent);
    m_previewWidget->update();
    m_progress->setValue(0);

    // Progress is posted to the GUI thread only when the permille changes.
    auto lastPermille = std::make_shared<std::atomic<int>>(-1);
    auto context = std::make_shared<Context>(
        [this, generation, lastPermille](double fraction, std::string_view) {
            const int permille = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * 1000));
            if (lastPermille->exchange(permille) != permille)
                QMetaObject::invokeMethod(
                    this, [this, generation, permille] { if (generation == m_generation) m_progress->setValue(permille); }, Qt::QueuedConnection);
            return true;
        },
        scene.get(), &m_registry);
    m_context = context;

    // Tiles come from the render's threads, one at a time: copy the pixels, queue them to the GUI
    // thread (a functor posted to `this` is dropped if the dock is gone; the job joins its thread first).
    auto onTile = [this, generation](const RenderTile& tile) {
        if (!tile.rgba || tile.width <= 0 || tile.height <= 0) return;
        QImage pixels = QImage(tile.rgba, tile.width, tile.height, tile.width * 4, QImage::Format_RGBA8888).copy();
        const QRect rect(tile.x, tile.y, tile.width, tile.height);
        QMetaObject::invokeMethod(this, [this, generation, rect, pixels] { showTile(generation, rect, pixels); }, Qt::QueuedConnection);
    };
    const SceneRenderer rendererCopy = *renderer;
    setBusy(true);
    setStatus(tr("Rendering %1 × %2, %3×%3 samples per pixel…").arg(request.width).arg(request.height).arg(request.samplesPerAxis));
    m_job.start(tr("Render"), [this, generation, rendererCopy, scene, request, context, onTile](JobContext&) -> BackgroundJob::Finish {
        auto result = std::make_shared<Result<RenderedImage>>(rendererCopy.render(*scene, request, *context, onTile));
        QStringList warnings;
        for (const auto& w : context->warnings()) warnings << QString::fromStdString(w.text());
        return [this, generation, result, warnings] { finishRender(generation, *result, warnings); };
    });
    return true;
}

void RenderDock::cancelRender() {
    if (!rendering()) return;
    if (m_context) m_context->cancel();
    m_context.reset();
    ++m_generation;  // late tiles and progress of the cancelled render are dropped
    m_job.cancel();  // and so is its result
    m_preview = m_image;
    m_previewWidget->update();
    m_progress->setValue(0);
    setBusy(false);
    setStatus(m_image.isNull() ? tr("Render cancelled") : tr("Render cancelled: the previous image stays"));
    emit renderFinished(false);
}

void RenderDock::showTile(quint64 generation, const QRect& rect, const QImage& pixels) {
    if (generation != m_generation || !rendering()) return;
    const QRect inside = rect.intersected(m_preview.rect());
    if (inside.isEmpty()) return;
    QPainter painter(&m_preview);
    painter.setCompositionMode(QPainter::CompositionMode_Source);
    painter.drawImage(inside.topLeft(), pixels, QRect(inside.topLeft() - rect.topLeft(), inside.size()));
    painter.end();
    // Repaint only the part of the preview the tile covers (scaled).
    const QRect target = m_previewWidget->imageRect();
    if (!target.isEmpty()) {
        const double sx = double(target.width()) / m_preview.width(), sy = double(target.height()) / m_preview.height();
        m_previewWidget->update(QRect(target.x() + int(std::floor(inside.x() * sx)) - 1, target.y() + int(std::floor(inside.y() * sy)) - 1,
                                      int(std::ceil(inside.width() * sx)) + 3, int(std::ceil(inside.height() * sy)) + 3));
    }
    emit tileShown(inside);
}

void RenderDock::finishRender(quint64 generation, const Result<RenderedImage>& result, const QStringList& warnings) {
    if (generation != m_generation) return;
    const bool wasCancelled = m_context && m_context->cancelled();
    m_context.reset();
    setBusy(false);
    if (!result || wasCancelled) {
        m_preview = m_image;
        m_previewWidget->update();
        m_progress->setValue(0);
        setStatus(wasCancelled ? tr("Render cancelled") : tr("The render failed: %1").arg(diagnosticsText(result.diagnostics())), !wasCancelled);
        emit renderFinished(false);
        return;
    }
    QImage image = imageFromRender(*result);
    if (image.isNull()) {
        m_preview = m_image;
        m_previewWidget->update();
        setStatus(tr("The renderer returned no image"), true);
        emit renderFinished(false);
        return;
    }
    m_image = std::move(image);
    m_preview = m_image;
    m_lastSeconds = result->seconds;
    m_lastRays = result->rays;
    m_previewWidget->update();
    m_progress->setValue(1000);
    m_saveButton->setEnabled(true);
    QString text = tr("%1 × %2 in %3 s, %4 rays")
                       .arg(m_image.width())
                       .arg(m_image.height())
                       .arg(result->seconds, 0, 'f', 2)
                       .arg(QLocale().toString(static_cast<qulonglong>(result->rays)));
    if (!warnings.isEmpty()) text += QStringLiteral("\n") + tr("Warnings: %1").arg(warnings.join(QStringLiteral("; ")));
    setStatus(text);
    emit renderFinished(true);
}

Status RenderDock::saveImage(const QString& path) const {
    if (m_image.isNull()) return Status::failure("there is no finished render to save", path.toStdString());
    QSaveFile file(path);  // a temporary file beside the target, renamed over it on commit
    if (!file.open(QIODevice::WriteOnly) || !m_image.save(&file, "PNG") || !file.commit())
        return Status::failure("cannot write the image: " + file.errorString().toStdString(), path.toStdString());
    return Ok{};
}

Status RenderDock::exportScene(const QString& path) const {
    auto scene = currentScene();
    if (!scene) return Status::failureFrom(scene);
    const RenderRequest request = currentRequest();
    if (!request.view) return Status::failure("there is no 3-D view to take the camera from", path.toStdString());
    const RenderView& view = *request.view;
    const NodeId root = scene->rootId();
    std::map<std::string, Value> camera{{"position", view.position}, {"target", view.target}, {"up", view.up},
                                        {"fov", view.verticalFovDegrees}};
    if (auto added = scene->insertTree([&] {
            NodeTree tree = singleNode("camera", "3-D view camera", std::move(camera));
            scene->assignIds(tree);
            return tree;
        }(), root);
        !added)
        return Status::failureFrom(added);
    // The renderers' headlight: a white point light at the camera when the scene has none.
    if (scene->findByType("light").empty()) {
        NodeTree tree = singleNode("light", "headlight", {{"kind", std::string("point")}, {"position", view.position}});
        scene->assignIds(tree);
        if (auto added = scene->insertTree(std::move(tree), root); !added) return Status::failureFrom(added);
    }
    return saveScene(*scene, path.toStdString());
}

void RenderDock::exportDialog() {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export scene"), QStringLiteral("scene.json"), tr("Isolab scene (*.json)"));
    if (path.isEmpty()) return;
    if (const auto status = exportScene(path); !status) setStatus(QString::fromStdString(status.errorText()), true);
    else setStatus(tr("Exported %1: isolab-cli render %1 -o render.png --width %2 --height %3").arg(path).arg(renderSize().width()).arg(renderSize().height()));
}

void RenderDock::saveDialog() {
    if (m_image.isNull()) return;
    const QString path = QFileDialog::getSaveFileName(this, tr("Save render"), QStringLiteral("render.png"), tr("PNG (*.png)"));
    if (path.isEmpty()) return;
    if (const auto status = saveImage(path); !status) setStatus(QString::fromStdString(status.errorText()), true);
    else setStatus(tr("Saved %1").arg(path));
}

}  // namespace isolab::app
