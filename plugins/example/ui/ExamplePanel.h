#pragma once
/// @file ExamplePanel.h
/// @brief The example plugin's Qt panel: the scale-mesh parameter form (generated from the
/// algorithm's table), a Run button, and the report of the last run.

#include <QWidget>

#include "isolab/plugin/ui/PanelFactory.h"

class QLabel;

namespace isolab::plugin {
class ParameterForm;
}

namespace isolab::example {

class ExamplePanel : public QWidget {
    Q_OBJECT
public:
    ExamplePanel(plugin::PanelHost& host, const plugin::Algorithm& algorithm, QWidget* parent = nullptr);
    plugin::ParameterForm* form() const { return m_form; }

public slots:
    /// Runs example.scale-mesh through the host with the form's values; shows the report or errors.
    void run();

private:
    plugin::PanelHost& m_host;
    std::string m_algorithmId;
    plugin::ParameterForm* m_form = nullptr;
    QLabel* m_status = nullptr;
};

}  // namespace isolab::example
