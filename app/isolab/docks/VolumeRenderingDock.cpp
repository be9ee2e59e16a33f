#include "VolumeRenderingDock.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QScrollArea>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "TransferFunctionEditor.h"

namespace isolab::app {

namespace {

// Merge ids: consecutive edits of one control are one undo step.
enum Merge { kNoMerge = 0, kScalarCurve = 1, kGradientCurve = 2, kCropBox = 3, kClip = 4, kQuality = 5 };

/// The clip plane choices: what side is kept, as a normal.
struct ClipChoice {
    const char* text;
    std::array<double, 3> normal;
};
const std::array<ClipChoice, 7> kClipChoices{{{"no clip plane", {0, 0, 0}},
                                               {"keep x ≥ (left of)", {1, 0, 0}},
                                               {"keep x ≤ (right of)", {-1, 0, 0}},
                                               {"keep y ≥ (posterior of)", {0, 1, 0}},
                                               {"keep y ≤ (anterior of)", {0, -1, 0}},
                                               {"keep z ≥ (superior to)", {0, 0, 1}},
                                               {"keep z ≤ (inferior to)", {0, 0, -1}}}};

std::vector<TransferPoint> gradientAsPoints(const std::vector<GradientPoint>& g) {
    std::vector<TransferPoint> points;
    for (const auto& p : g) points.push_back({p.magnitude, p.opacity, {1, 1, 1}});
    return points;
}

std::vector<GradientPoint> pointsAsGradient(const std::vector<TransferPoint>& points) {
    std::vector<GradientPoint> g;
    for (const auto& p : points) g.push_back({p.value, p.opacity});
    return g;
}

}  // namespace

VolumeRenderingCommand::VolumeRenderingCommand(VolumeRenderingDock& dock, std::string key, VolumeRenderingSettings before,
                                               VolumeRenderingSettings after, const QString& text, int mergeId)
    : m_dock(dock), m_key(std::move(key)), m_before(std::move(before)), m_after(std::move(after)), m_mergeId(mergeId) {
    setText(text);
}

void VolumeRenderingCommand::redo() { m_dock.setSettingsOf(m_key, m_after); }
void VolumeRenderingCommand::undo() { m_dock.setSettingsOf(m_key, m_before); }

bool VolumeRenderingCommand::mergeWith(const QUndoCommand* other) {
    const auto* next = dynamic_cast<const VolumeRenderingCommand*>(other);
    if (!next || next->m_key != m_key || next->m_mergeId != m_mergeId) return false;
    m_after = next->m_after;
    return true;
}

VolumeRenderingDock::VolumeRenderingDock(QUndoStack* undoStack, QWidget* parent) : QDockWidget(tr("Volume rendering"), parent), m_undoStack(undoStack) {
    setObjectName(QStringLiteral("VolumeRenderingDock"));
    auto* body = new QWidget;
    auto* layout = new QVBoxLayout(body);

    auto* top = new QFormLayout;
    m_enabled = new QCheckBox(tr("Show the volume in the 3-D view"));
    top->addRow(m_enabled);
    m_preset = new QComboBox;
    for (const auto& name : volumeRenderingPresetNames()) m_preset->addItem(QString::fromStdString(name));
    m_preset->addItem(tr("(edited)"));
    top->addRow(tr("Preset"), m_preset);
    m_mode = new QComboBox;
    m_mode->addItem(tr("Composite"), static_cast<int>(VolumeRenderMode::Composite));
    m_mode->addItem(tr("Maximum intensity (MIP)"), static_cast<int>(VolumeRenderMode::MaximumIntensity));
    m_mode->addItem(tr("Minimum intensity (MinIP)"), static_cast<int>(VolumeRenderMode::MinimumIntensity));
    top->addRow(tr("Mode"), m_mode);
    m_shading = new QCheckBox(tr("Shading (composite)"));
    top->addRow(m_shading);
    layout->addLayout(top);

    auto* curveLabel = new QLabel(tr("Opacity and colour: drag a point, double-click to add one (on a point: its colour), right-click to remove"));
    curveLabel->setWordWrap(true);
    layout->addWidget(curveLabel);
    m_scalarEditor = new TransferFunctionEditor(true);
    layout->addWidget(m_scalarEditor);
    m_gradientOn = new QCheckBox(tr("Gradient opacity (by gradient, per mm)"));
    layout->addWidget(m_gradientOn);
    m_gradientEditor = new TransferFunctionEditor(false);
    m_gradientEditor->setMinimumHeight(70);
    m_gradientEditor->setRange(0, 200);
    layout->addWidget(m_gradientEditor);

    auto* cropGroup = new QGroupBox(tr("Crop and clip (LPS mm)"));
    auto* crop = new QGridLayout(cropGroup);
    m_crop = new QCheckBox(tr("Crop box"));
    crop->addWidget(m_crop, 0, 0);
    const char* axes[3] = {"x (R→L)", "y (A→P)", "z (I→S)"};
    for (int a = 0; a < 3; ++a) {
        crop->addWidget(new QLabel(QString::fromUtf8(axes[a])), a + 1, 0);
        for (int side = 0; side < 2; ++side) {
            auto* box = new QDoubleSpinBox;
            box->setRange(-5000, 5000);
            box->setDecimals(1);
            box->setSuffix(QStringLiteral(" mm"));
            m_cropBox[static_cast<std::size_t>(2 * a + side)] = box;
            crop->addWidget(box, a + 1, side + 1);
        }
    }
    m_cropHandles = new QCheckBox(tr("Drag in the 3-D view"));
    m_cropHandles->setObjectName(QStringLiteral("cropHandles"));
    m_cropHandles->setToolTip(tr("Show the crop box's handles in the 3-D view: drag a face to move it, the centre to move the box"));
    crop->addWidget(m_cropHandles, 0, 1, 1, 2);
    // Up to three axis clip planes (the GPU ray caster takes eight planes, the crop box six of them).
    for (std::size_t row = 0; row < kClipRows; ++row) {
        auto* axis = new QComboBox;
        axis->setObjectName(QStringLiteral("clipAxis%1").arg(row));
        for (const auto& choice : kClipChoices) axis->addItem(QString::fromUtf8(choice.text));
        auto* position = new QDoubleSpinBox;
        position->setObjectName(QStringLiteral("clipPosition%1").arg(row));
        position->setRange(-5000, 5000);
        position->setDecimals(1);
        position->setSuffix(QStringLiteral(" mm"));
        m_clipAxis[row] = axis;
        m_clipPosition[row] = position;
        crop->addWidget(axis, 4 + static_cast<int>(row), 0, 1, 2);
        crop->addWidget(position, 4 + static_cast<int>(row), 2);
    }
    layout->addWidget(cropGroup);

    auto* quality = new QFormLayout;
    m_interactive = new QCheckBox(tr("Faster while the camera moves"));
    quality->addRow(m_interactive);
    m_interactiveFactor = new QDoubleSpinBox;
    m_interactiveFactor->setRange(1, 16);
    m_interactiveFactor->setDecimals(1);
    m_interactiveFactor->setPrefix(QStringLiteral("× "));
    quality->addRow(tr("Sample distance while moving"), m_interactiveFactor);
    layout->addLayout(quality);
    m_status = new QLabel;
    m_status->setWordWrap(true);
    layout->addWidget(m_status);
    layout->addStretch(1);

    auto* scroll = new QScrollArea;
    scroll->setWidgetResizable(true);
    scroll->setWidget(body);
    setWidget(scroll);

    connect(m_enabled, &QCheckBox::toggled, this, [this](bool on) {
        if (!m_syncing) setRenderingEnabled(on);
    });
    connect(m_preset, QOverload<int>::of(&QComboBox::activated), this, [this](int index) {
        if (m_syncing || index < 0 || index >= static_cast<int>(volumeRenderingPresetNames().size())) return;
        applyPreset(volumeRenderingPresetNames()[static_cast<std::size_t>(index)]);
    });
    connect(m_mode, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this] { editFromWidgets(tr("Volume rendering mode")); });
    connect(m_shading, &QCheckBox::toggled, this, [this] { editFromWidgets(tr("Volume rendering shading")); });
    connect(m_gradientOn, &QCheckBox::toggled, this, [this](bool on) {
        if (m_syncing) return;
        VolumeRenderingSettings s = fromWidgets();
        s.gradientOpacity = on ? std::vector<GradientPoint>{{0, 0.2}, {60, 1}} : std::vector<GradientPoint>{};
        s.preset.clear();
        changeSettings(s, tr("Gradient opacity %1").arg(on ? tr("on") : tr("off")));
    });
    connect(m_scalarEditor, &TransferFunctionEditor::pointsDragged, this, [this](const std::vector<TransferPoint>& points) {
        VolumeRenderingSettings s = m_settings;
        s.points = points;
        emit settingsPreviewed(s);
    });
    connect(m_scalarEditor, &TransferFunctionEditor::pointsEdited, this, [this] { editFromWidgets(tr("Edit opacity and colour"), kScalarCurve); });
    connect(m_gradientEditor, &TransferFunctionEditor::pointsDragged, this, [this](const std::vector<TransferPoint>& points) {
        VolumeRenderingSettings s = m_settings;
        s.gradientOpacity = pointsAsGradient(points);
        emit settingsPreviewed(s);
    });
    connect(m_gradientEditor, &TransferFunctionEditor::pointsEdited, this, [this] { editFromWidgets(tr("Edit gradient opacity"), kGradientCurve); });
    connect(m_crop, &QCheckBox::toggled, this, [this] { editFromWidgets(tr("Volume crop box")); });
    for (auto* box : m_cropBox)
        connect(box, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this] { editFromWidgets(tr("Volume crop box"), kCropBox); });
    for (std::size_t row = 0; row < kClipRows; ++row) {
        connect(m_clipAxis[row], QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this] { editFromWidgets(tr("Volume clip plane")); });
        connect(m_clipPosition[row], QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
                [this, row] { editFromWidgets(tr("Volume clip plane"), kClip + static_cast<int>(row) * 16); });
    }
    connect(m_cropHandles, &QCheckBox::toggled, this, &VolumeRenderingDock::cropHandlesToggled);
    connect(m_interactive, &QCheckBox::toggled, this, [this] { editFromWidgets(tr("Volume interactive quality")); });
    connect(m_interactiveFactor, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this] { editFromWidgets(tr("Volume interactive quality"), kQuality); });
    setDataset({}, true, -1000, 2000);
}

void VolumeRenderingDock::setDataset(const std::string& key, bool ct, double low, double high, const std::optional<std::array<double, 6>>& boundsMm) {
    if (!m_key.empty()) m_saved[m_key] = m_settings;
    m_key = key;
    m_ct = ct;
    m_low = low;
    m_high = high > low ? high : low + 1;
    m_bounds = boundsMm;
    const auto it = m_saved.find(key);
    m_settings = it != m_saved.end() ? it->second : defaultVolumeRendering(ct, m_low, m_high, m_bounds);
    syncWidgets();
    emit settingsChanged(m_settings);
}

void VolumeRenderingDock::setRenderingEnabled(bool on) {
    if (on == m_settings.enabled) return;
    VolumeRenderingSettings s = m_settings;
    s.enabled = on;
    changeSettings(s, on ? tr("Volume rendering on") : tr("Volume rendering off"));
}

bool VolumeRenderingDock::applyPreset(const std::string& name) {
    auto preset = volumeRenderingPreset(name, m_low, m_high, m_settings);
    if (!preset) return false;
    preset->enabled = true;  // choosing a preset means showing it
    changeSettings(*preset, tr("Volume rendering preset %1").arg(QString::fromStdString(name)));
    return true;
}

void VolumeRenderingDock::changeSettings(const VolumeRenderingSettings& after, const QString& text, int mergeId) {
    if (after == m_settings) return;
    if (!m_undoStack) {
        setSettingsOf(m_key, after);
        return;
    }
    m_undoStack->push(new VolumeRenderingCommand(*this, m_key, m_settings, after, text, mergeId));
}

void VolumeRenderingDock::setSettingsOf(const std::string& key, const VolumeRenderingSettings& settings) {
    if (key != m_key) {
        m_saved[key] = settings;
        return;
    }
    m_settings = settings;
    syncWidgets();
    emit settingsChanged(m_settings);
}

std::map<std::string, VolumeRenderingSettings> VolumeRenderingDock::allSettings() const {
    auto all = m_saved;
    if (!m_key.empty()) all[m_key] = m_settings;
    return all;
}

void VolumeRenderingDock::restoreAll(const std::map<std::string, VolumeRenderingSettings>& all) {
    m_saved = all;
    const auto it = all.find(m_key);
    m_settings = it != all.end() ? it->second : defaultVolumeRendering(m_ct, m_low, m_high, m_bounds);
    syncWidgets();
    emit settingsChanged(m_settings);
}

void VolumeRenderingDock::showStatus(const VolumeRenderingStatus& status) {
    QStringList lines;
    if (!status.hasVolume) lines << tr("No volume loaded.");
    else if (!status.error.empty()) lines << QString::fromStdString(status.error);
    else if (status.shown) {
        lines << tr("Mapper: %1; sample distance %2 mm").arg(QString::fromStdString(status.mapper)).arg(status.sampleDistanceMm, 0, 'g', 3);
        if (!status.gridDescription.empty()) lines << tr("Grid: %1").arg(QString::fromStdString(status.gridDescription));
    }
    m_status->setText(lines.join('\n'));
}

void VolumeRenderingDock::syncWidgets() {
    m_syncing = true;
    const auto& s = m_settings;
    m_enabled->setChecked(s.enabled);
    const auto& names = volumeRenderingPresetNames();
    const auto found = std::find(names.begin(), names.end(), s.preset);
    m_preset->setCurrentIndex(found != names.end() ? static_cast<int>(found - names.begin()) : static_cast<int>(names.size()));
    m_mode->setCurrentIndex(m_mode->findData(static_cast<int>(s.mode)));
    m_shading->setChecked(s.shading);
    // CT: air to dense bone (points beyond are drawn at the edge); else the data's 1st–99th percentile.
    m_scalarEditor->setRange(m_ct ? -1024 : m_low, m_ct ? 1500 : m_high);
    m_scalarEditor->setPoints(s.points);
    m_gradientOn->setChecked(!s.gradientOpacity.empty());
    m_gradientEditor->setEnabled(!s.gradientOpacity.empty());
    m_gradientEditor->setPoints(gradientAsPoints(s.gradientOpacity));
    m_crop->setChecked(s.cropping);
    for (std::size_t i = 0; i < 6; ++i) m_cropBox[i]->setValue(s.cropMm[i]);
    // The axis planes fill the rows in order; any others (oblique ones from a session, or more
    // than the rows) are kept as they are.
    std::size_t row = 0;
    for (const auto& plane : s.clipPlanes) {
        if (row == kClipRows) break;
        for (int c = 1; c < static_cast<int>(kClipChoices.size()); ++c)
            if (kClipChoices[static_cast<std::size_t>(c)].normal == plane.normal) {
                const auto& n = plane.normal;
                m_clipAxis[row]->setCurrentIndex(c);
                m_clipPosition[row]->setValue(n[0] != 0 ? plane.originMm[0] : n[1] != 0 ? plane.originMm[1] : plane.originMm[2]);
                ++row;
                break;
            }
    }
    for (; row < kClipRows; ++row) {
        m_clipAxis[row]->setCurrentIndex(0);
        m_clipPosition[row]->setValue(0);
    }
    m_interactive->setChecked(s.interactiveQuality);
    m_interactiveFactor->setValue(s.interactiveFactor);
    m_syncing = false;
}

VolumeRenderingSettings VolumeRenderingDock::fromWidgets() const {
    VolumeRenderingSettings s = m_settings;
    s.mode = static_cast<VolumeRenderMode>(m_mode->currentData().toInt());
    s.shading = m_shading->isChecked();
    s.points = m_scalarEditor->points();
    if (!s.gradientOpacity.empty()) s.gradientOpacity = pointsAsGradient(m_gradientEditor->points());
    s.cropping = m_crop->isChecked();
    for (std::size_t i = 0; i < 6; ++i) s.cropMm[i] = m_cropBox[i]->value();
    // The rows' planes, then the planes the rows do not show (see syncWidgets).
    std::vector<ClipPlane> rest;
    std::size_t shown = 0;
    for (const auto& plane : s.clipPlanes) {
        const bool axis = std::any_of(kClipChoices.begin() + 1, kClipChoices.end(), [&](const ClipChoice& c) { return c.normal == plane.normal; });
        if (axis && shown < kClipRows) ++shown;
        else rest.push_back(plane);
    }
    s.clipPlanes.clear();
    for (std::size_t row = 0; row < kClipRows; ++row) {
        const int clip = m_clipAxis[row]->currentIndex();
        if (clip <= 0) continue;
        ClipPlane plane;
        plane.normal = kClipChoices[static_cast<std::size_t>(clip)].normal;
        for (std::size_t a = 0; a < 3; ++a)
            if (plane.normal[a] != 0) plane.originMm[a] = m_clipPosition[row]->value();
        s.clipPlanes.push_back(plane);
    }
    s.clipPlanes.insert(s.clipPlanes.end(), rest.begin(), rest.end());
    s.interactiveQuality = m_interactive->isChecked();
    s.interactiveFactor = m_interactiveFactor->value();
    return s;
}

void VolumeRenderingDock::cropBoxDragged(const std::array<double, 6>& boundsMm, bool final) {
    VolumeRenderingSettings s = m_settings;
    s.cropping = true;
    s.cropMm = boundsMm;
    if (final) changeSettings(s, tr("Volume crop box"), kNoMerge);
    else emit settingsPreviewed(s);
}

void VolumeRenderingDock::editFromWidgets(const QString& text, int mergeId) {
    if (m_syncing) return;
    VolumeRenderingSettings s = fromWidgets();
    if (s.points != m_settings.points || s.gradientOpacity != m_settings.gradientOpacity || s.mode != m_settings.mode ||
        s.shading != m_settings.shading)
        s.preset.clear();
    changeSettings(s, text, mergeId);
}

}  // namespace isolab::app
