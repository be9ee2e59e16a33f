#pragma once
/// @file VolumeRenderingDock.h
/// @brief The "Volume rendering" dock: on/off, presets (CT bone, CT soft tissue, CT lung, CT MIP,
/// MR default, MR MIP), render mode (composite, MIP, MinIP), shading, the scalar opacity and colour
/// curve and the gradient opacity (TransferFunctionEditor), a crop box (typed, or dragged by its
/// handles in the 3-D view) and up to three axis clip planes in LPS mm,
/// and the interactive quality. It keeps the settings of every dataset seen (by datasetKey) for the
/// session file, and every change is a step on the window's undo stack (drags of a curve merge).

#include <QDockWidget>
#include <QUndoCommand>

#include <array>
#include <map>
#include <string>

#include "core/VolumeRenderingSettings.h"
#include "views/VolumeRendering.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QUndoStack;

namespace isolab::app {

class TransferFunctionEditor;

class VolumeRenderingDock : public QDockWidget {
    Q_OBJECT
public:
    VolumeRenderingDock(QUndoStack* undoStack, QWidget* parent = nullptr);

    /// The dataset shown: its saved settings, else defaultVolumeRendering (no undo step; the crop
    /// box @p boundsMm). The MR presets spread over @p low..@p high (the 1st–99th percentile), as do
    /// the curve editors.
    void setDataset(const std::string& key, bool ct, double low, double high, const std::optional<std::array<double, 6>>& boundsMm = std::nullopt);
    const std::string& datasetKey() const { return m_key; }
    const VolumeRenderingSettings& settings() const { return m_settings; }

    /// One undo step each.
    void setRenderingEnabled(bool on);
    /// Fails (returns false) for an unknown name.
    bool applyPreset(const std::string& name);
    /// Replaces the settings as one undo step named @p text; @p mergeId > 0 merges consecutive
    /// steps with the same id (a spin box stepping, a curve being edited).
    void changeSettings(const VolumeRenderingSettings& after, const QString& text, int mergeId = 0);

    /// The settings of dataset @p key, without an undo step (the undo commands, sessions).
    void setSettingsOf(const std::string& key, const VolumeRenderingSettings& settings);
    /// Every dataset's settings (the one shown included): the session's "volumeRendering".
    std::map<std::string, VolumeRenderingSettings> allSettings() const;
    /// A session's settings: replaces the remembered ones; the dataset shown takes its own.
    void restoreAll(const std::map<std::string, VolumeRenderingSettings>& all);

    /// The view's status (mapper used, grid), shown under the controls.
    void showStatus(const VolumeRenderingStatus& status);

    TransferFunctionEditor* scalarEditor() const { return m_scalarEditor; }
    TransferFunctionEditor* gradientEditor() const { return m_gradientEditor; }
    QComboBox* presetBox() const { return m_preset; }
    /// "Drag in the 3-D view": the crop box's handles shown in the 3-D view (cropHandlesToggled).
    QCheckBox* cropHandlesBox() const { return m_cropHandles; }
    /// The crop box dragged in the 3-D view: @p final false while dragging (the view follows, no
    /// undo step), true on release (one undo step, "Volume crop box"). Turns cropping on.
    void cropBoxDragged(const std::array<double, 6>& boundsMm, bool final);

signals:
    /// The settings shown changed (any cause: an edit, an undo, another dataset, a session).
    void settingsChanged(const VolumeRenderingSettings& settings);
    /// A curve is being dragged: the view follows without an undo step.
    void settingsPreviewed(const VolumeRenderingSettings& settings);
    /// The crop box handles in the 3-D view were switched on or off.
    void cropHandlesToggled(bool on);

private:
    void syncWidgets();
    VolumeRenderingSettings fromWidgets() const;
    void editFromWidgets(const QString& text, int mergeId = 0);

    QUndoStack* m_undoStack;
    std::string m_key;
    bool m_ct = true;
    double m_low = 0, m_high = 1;
    std::optional<std::array<double, 6>> m_bounds;
    VolumeRenderingSettings m_settings;
    std::map<std::string, VolumeRenderingSettings> m_saved;
    bool m_syncing = false;

    QCheckBox* m_enabled = nullptr;
    QComboBox* m_preset = nullptr;
    QComboBox* m_mode = nullptr;
    QCheckBox* m_shading = nullptr;
    TransferFunctionEditor* m_scalarEditor = nullptr;
    QCheckBox* m_gradientOn = nullptr;
    TransferFunctionEditor* m_gradientEditor = nullptr;
    QCheckBox* m_crop = nullptr;
    std::array<QDoubleSpinBox*, 6> m_cropBox{};
    static constexpr std::size_t kClipRows = 3;
    std::array<QComboBox*, kClipRows> m_clipAxis{};
    std::array<QDoubleSpinBox*, kClipRows> m_clipPosition{};
    QCheckBox* m_cropHandles = nullptr;
    QCheckBox* m_interactive = nullptr;
    QDoubleSpinBox* m_interactiveFactor = nullptr;
    QLabel* m_status = nullptr;
};

/// A change of one dataset's volume rendering settings (before and after held, no recompute).
class VolumeRenderingCommand : public QUndoCommand {
public:
    VolumeRenderingCommand(VolumeRenderingDock& dock, std::string key, VolumeRenderingSettings before, VolumeRenderingSettings after,
                           const QString& text, int mergeId);
    void redo() override;
    void undo() override;
    int id() const override { return m_mergeId > 0 ? 3000 + m_mergeId : -1; }
    bool mergeWith(const QUndoCommand* other) override;

private:
    VolumeRenderingDock& m_dock;
    std::string m_key;
    VolumeRenderingSettings m_before, m_after;
    int m_mergeId;
};

}  // namespace isolab::app
