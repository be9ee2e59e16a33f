#pragma once
/// @file AlgorithmPanel.h
/// @brief A dock panel for one plugin algorithm: the parameter form generated from the algorithm's
/// table (ParameterForm), "Preview" (runs with add-to-scene and no output file, so the result
/// appears in the 3D view through the scene), "Live preview" (previews again a moment after every
/// change of the form; failures then show in the panel only), "Run" (as entered), and the report
/// of the last run.
/// In the static library isolab_plugin_shared_ui (plugins/shared), linked by the ui modules of the
/// primitives and sweeps plugins.

#include <QWidget>

#include <string>

#include "isolab/plugin/ui/PanelFactory.h"

class QCheckBox;
class QLabel;
class QTimer;

namespace isolab::plugin {
class ParameterForm;
}

namespace isolab::spec {

class AlgorithmPanel : public QWidget {
    Q_OBJECT
public:
    /// @p livePreview: the "Live preview" box starts ticked.
    AlgorithmPanel(plugin::PanelHost& host, const plugin::Algorithm& algorithm, QWidget* parent = nullptr, bool livePreview = false);
    plugin::ParameterForm* form() const { return m_form; }
    QLabel* status() const { return m_status; }
    QCheckBox* liveBox() const { return m_live; }

public slots:
    /// Runs with the form's values; shows the report or the diagnostics.
    void run();
    /// Runs with add-to-scene on and no output file: the result becomes a node of the document.
    void preview();

private:
    void runWith(plugin::ParameterValues values, bool quiet = false);
    /// The form's values with add-to-scene on and no output file.
    plugin::ParameterValues previewValues() const;
    /// The live preview's run, once the host is free.
    void livePreview();

    plugin::PanelHost& m_host;
    std::string m_algorithmId;
    plugin::ParameterForm* m_form = nullptr;
    QLabel* m_status = nullptr;
    QCheckBox* m_live = nullptr;
    QTimer* m_liveTimer = nullptr;
};

/// A factory making AlgorithmPanels for one algorithm id.
class AlgorithmPanelFactory : public plugin::PanelFactory {
public:
    AlgorithmPanelFactory(std::string algorithmId, QString title, bool livePreview = false)
        : m_id(std::move(algorithmId)), m_title(std::move(title)), m_livePreview(livePreview) {}
    std::string algorithmId() const override { return m_id; }
    QString title() const override { return m_title; }
    QWidget* createPanel(plugin::PanelHost& host, QWidget* parent) const override;

private:
    std::string m_id;
    QString m_title;
    bool m_livePreview = false;
};

}  // namespace isolab::spec
