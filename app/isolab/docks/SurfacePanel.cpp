#include "SurfacePanel.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QListWidget>
#include <QMenu>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace isolab::app {

namespace {
constexpr int kSliderSteps = 2000;

QColor toQColor(const std::array<double, 3>& c) { return QColor::fromRgbF(c[0], c[1], c[2]); }
}  // namespace

SurfacePanel::SurfacePanel(QWidget* parent) : QDockWidget(tr("Isosurfaces"), parent) {
    setObjectName(QStringLiteral("SurfacePanel"));
    auto* body = new QWidget(this);
    auto* column = new QVBoxLayout(body);
    m_list = new QListWidget(body);
    m_list->setMaximumHeight(110);
    column->addWidget(m_list);

    auto* buttons = new QHBoxLayout();
    m_addButton = new QToolButton(body);
    m_addButton->setText(tr("Add"));
    m_addButton->setPopupMode(QToolButton::InstantPopup);
    auto* addMenu = new QMenu(m_addButton);
    addMenu->addAction(tr("At the current level"), this, [this] {
        emit addRequested(tr("Surface"), m_levelBox->value(), {0.85, 0.75, 0.55}, 1.0);
    });
    for (const auto& preset : ctSurfacePresets()) {
        addMenu->addAction(tr("CT %1 (%2 HU)").arg(QString::fromUtf8(preset.name)).arg(preset.levelHu), this, [this, preset] {
            emit addRequested(QString::fromUtf8(preset.name), preset.levelHu, preset.colour, preset.opacity);
        });
    }
    m_addButton->setMenu(addMenu);
    buttons->addWidget(m_addButton);
    m_removeButton = new QPushButton(tr("Remove"), body);
    connect(m_removeButton, &QPushButton::clicked, this, [this] {
        if (m_selectedId) emit removeRequested(m_selectedId);
    });
    buttons->addWidget(m_removeButton);
    m_exportButton = new QPushButton(tr("Export…"), body);
    connect(m_exportButton, &QPushButton::clicked, this, [this] {
        if (m_selectedId) emit exportRequested(m_selectedId);
    });
    buttons->addWidget(m_exportButton);
    column->addLayout(buttons);

    auto* form = new QFormLayout();
    m_slider = new QSlider(Qt::Horizontal, body);
    m_slider->setRange(0, kSliderSteps);
    m_levelBox = new QDoubleSpinBox(body);
    m_levelBox->setDecimals(1);
    m_levelBox->setRange(-1e9, 1e9);
    m_levelBox->setKeyboardTracking(false);
    m_levelBox->setObjectName(QStringLiteral("levelBox"));
    auto* levelRow = new QHBoxLayout();
    levelRow->addWidget(m_slider, 1);
    levelRow->addWidget(m_levelBox);
    form->addRow(tr("Level"), levelRow);
    m_colourButton = new QPushButton(body);
    m_colourButton->setToolTip(tr("Surface colour"));
    form->addRow(tr("Colour"), m_colourButton);
    m_opacity = new QSlider(Qt::Horizontal, body);
    m_opacity->setRange(0, 100);
    form->addRow(tr("Opacity"), m_opacity);
    m_visible = new QCheckBox(tr("Visible"), body);
    form->addRow(QString(), m_visible);
    m_smooth = new QCheckBox(tr("Smooth (Taubin)"), body);
    m_smoothIterations = new QSpinBox(body);
    m_smoothIterations->setRange(1, 10000);
    m_smoothIterations->setValue(10);
    m_smoothIterations->setSuffix(tr(" iterations"));
    m_smoothIterations->setKeyboardTracking(false);
    auto* smoothRow = new QHBoxLayout();
    smoothRow->addWidget(m_smooth);
    smoothRow->addWidget(m_smoothIterations, 1);
    form->addRow(tr("Smoothing"), smoothRow);
    m_decimate = new QCheckBox(tr("Decimate, keep"), body);
    m_decimateFraction = new QDoubleSpinBox(body);
    m_decimateFraction->setDecimals(2);
    m_decimateFraction->setRange(0.01, 1.0);
    m_decimateFraction->setSingleStep(0.05);
    m_decimateFraction->setValue(0.5);
    m_decimateFraction->setSuffix(tr(" of triangles"));
    m_decimateFraction->setKeyboardTracking(false);
    auto* decimateRow = new QHBoxLayout();
    decimateRow->addWidget(m_decimate);
    decimateRow->addWidget(m_decimateFraction, 1);
    form->addRow(tr("Decimation"), decimateRow);
    m_largest = new QCheckBox(tr("Largest component only"), body);
    m_largest->setObjectName(QStringLiteral("largestComponent"));
    m_largest->setToolTip(tr("Keep only the connected piece with the most triangles (before smoothing and decimation), "
                             "as isolab-cli iso --largest"));
    form->addRow(tr("Components"), m_largest);
    column->addLayout(form);
    column->addStretch(1);
    setWidget(body);

    connect(m_list, &QListWidget::currentRowChanged, this, [this](int row) {
        m_selectedId = row >= 0 && row < static_cast<int>(m_layers.size()) ? m_layers[static_cast<std::size_t>(row)].id : 0;
        showSelected();
    });
    // Live: every slider step asks for a new extraction (the newest supersedes the older ones).
    connect(m_slider, &QSlider::valueChanged, this, [this](int value) {
        const double level = levelOfSlider(value);
        {
            const QSignalBlocker block(m_levelBox);
            m_levelBox->setValue(level);
        }
        if (m_selectedId) emit levelRequested(m_selectedId, level);
    });
    connect(m_levelBox, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double level) {
        {
            const QSignalBlocker block(m_slider);
            m_slider->setValue(sliderOfLevel(level));
        }
        if (m_selectedId) emit levelRequested(m_selectedId, level);
    });
    auto appearance = [this](std::array<double, 3> colour, double opacity, bool visible) {
        if (m_selectedId) emit appearanceRequested(m_selectedId, colour, opacity, visible);
    };
    connect(m_colourButton, &QPushButton::clicked, this, [this, appearance] {
        const auto* layer = selected();
        if (!layer) return;
        const QColor colour = QColorDialog::getColor(toQColor(layer->colour), this, tr("Surface colour"));
        if (colour.isValid()) appearance({colour.redF(), colour.greenF(), colour.blueF()}, layer->opacity, layer->visible);
    });
    connect(m_opacity, &QSlider::sliderReleased, this, [this, appearance] {
        if (const auto* layer = selected()) appearance(layer->colour, m_opacity->value() / 100.0, layer->visible);
    });
    connect(m_opacity, &QSlider::valueChanged, this, [this, appearance](int value) {
        if (m_opacity->isSliderDown()) return;  // committed on release
        if (const auto* layer = selected()) appearance(layer->colour, value / 100.0, layer->visible);
    });
    connect(m_visible, &QCheckBox::toggled, this, [this, appearance](bool on) {
        if (const auto* layer = selected()) appearance(layer->colour, layer->opacity, on);
    });
    auto postChanged = [this] {
        const auto* layer = selected();
        if (!layer) return;
        const SurfacePostProcessing post = postProcessing();
        if (post != layer->post) emit postProcessRequested(m_selectedId, post);
    };
    connect(m_smooth, &QCheckBox::toggled, this, postChanged);
    connect(m_decimate, &QCheckBox::toggled, this, postChanged);
    connect(m_largest, &QCheckBox::toggled, this, postChanged);
    connect(m_smoothIterations, qOverload<int>(&QSpinBox::valueChanged), this, [this, postChanged] {
        if (m_smooth->isChecked()) postChanged();
    });
    connect(m_decimateFraction, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this, postChanged] {
        if (m_decimate->isChecked()) postChanged();
    });
    setSurfaces({}, 0, 1, false);
}

SurfacePostProcessing SurfacePanel::postProcessing() const {
    SurfacePostProcessing post;
    if (m_smooth->isChecked()) post.smoothIterations = m_smoothIterations->value();
    if (m_decimate->isChecked()) post.decimateFraction = m_decimateFraction->value();
    post.largest = m_largest->isChecked();
    return post;
}

double SurfacePanel::levelOfSlider(int value) const { return m_min + (m_max - m_min) * value / kSliderSteps; }
int SurfacePanel::sliderOfLevel(double level) const {
    if (!(m_max > m_min)) return 0;
    return static_cast<int>(std::lround(std::clamp((level - m_min) / (m_max - m_min), 0.0, 1.0) * kSliderSteps));
}

const SurfaceLayer* SurfacePanel::selected() const {
    for (const auto& l : m_layers)
        if (l.id == m_selectedId) return &l;
    return nullptr;
}

void SurfacePanel::setSurfaces(const std::vector<SurfaceLayer>& layers, double dataMin, double dataMax, bool ct) {
    m_layers = layers;
    m_min = dataMin;
    m_max = dataMax > dataMin ? dataMax : dataMin + 1;
    m_ct = ct;
    if (!selected()) m_selectedId = m_layers.empty() ? 0 : m_layers.back().id;
    const QSignalBlocker block(m_list);
    m_list->clear();
    int row = -1;
    for (std::size_t i = 0; i < m_layers.size(); ++i) {
        const auto& l = m_layers[i];
        const QString text = QStringLiteral("%1 — %2%3%4")
                                 .arg(QString::fromStdString(l.name))
                                 .arg(l.level)
                                 .arg(ct ? QStringLiteral(" HU") : QString())
                                 .arg(l.mesh ? QStringLiteral("  (%1 triangles)").arg(static_cast<qulonglong>(l.mesh->triangleCount())) : QString());
        auto* item = new QListWidgetItem(text, m_list);
        QPixmap swatch(12, 12);
        swatch.fill(toQColor(l.colour));
        item->setIcon(QIcon(swatch));
        if (l.id == m_selectedId) row = static_cast<int>(i);
    }
    m_list->setCurrentRow(row);
    showSelected();
}

void SurfacePanel::select(int id) {
    m_selectedId = id;
    setSurfaces(m_layers, m_min, m_max, m_ct);
}

void SurfacePanel::showSelected() {
    const auto* layer = selected();
    for (QWidget* w : std::initializer_list<QWidget*>{m_removeButton, m_exportButton, m_colourButton, m_opacity, m_visible, m_smooth,
                                                      m_smoothIterations, m_decimate, m_decimateFraction, m_largest})
        w->setEnabled(layer != nullptr);
    m_slider->setEnabled(layer != nullptr);
    m_levelBox->setEnabled(layer != nullptr);
    if (!layer) return;
    if (!m_slider->isSliderDown() && !m_levelBox->hasFocus()) {
        const QSignalBlocker b1(m_slider), b2(m_levelBox);
        m_slider->setValue(sliderOfLevel(layer->level));
        m_levelBox->setValue(layer->level);
    }
    const QSignalBlocker b3(m_opacity), b4(m_visible);
    m_opacity->setValue(static_cast<int>(std::lround(layer->opacity * 100)));
    m_visible->setChecked(layer->visible);
    const QSignalBlocker b5(m_smooth), b6(m_smoothIterations), b7(m_decimate), b8(m_decimateFraction), b9(m_largest);
    m_largest->setChecked(layer->post.largest);
    m_smooth->setChecked(layer->post.smoothIterations > 0);
    if (layer->post.smoothIterations > 0) m_smoothIterations->setValue(layer->post.smoothIterations);
    m_decimate->setChecked(layer->post.decimateFraction < 1);
    if (layer->post.decimateFraction < 1) m_decimateFraction->setValue(layer->post.decimateFraction);
    m_colourButton->setStyleSheet(QStringLiteral("background: %1").arg(toQColor(layer->colour).name()));
}

}  // namespace isolab::app
