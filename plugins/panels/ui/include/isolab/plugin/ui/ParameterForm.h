#pragma once
/// @file ParameterForm.h
/// @brief A form generated from a ParameterSpec table (GUI/CLI parity: the same table makes the
/// CLI options): a check box, spin box, combo box, line edit or file chooser per parameter, with
/// ranges, units as suffixes, defaults and help as tooltips.

#include <QWidget>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "isolab/plugin/Parameter.h"

namespace isolab::plugin {

class ParameterForm : public QWidget {
    Q_OBJECT
public:
    explicit ParameterForm(std::vector<ParameterSpec> specs, QWidget* parent = nullptr);

    /// The values as entered (empty fields of parameters without a default are left out, so
    /// validation reports them as required).
    ParameterValues values() const;
    /// Sets the widgets of the named parameters (unknown names are ignored).
    void setValues(const ParameterValues& values);
    const std::vector<ParameterSpec>& specs() const { return m_specs; }
    /// The editor widget of a parameter (for tests and custom layouts), or nullptr.
    QWidget* editor(const std::string& name) const;

signals:
    void changed();

private:
    std::vector<ParameterSpec> m_specs;
    std::map<std::string, QWidget*> m_editors;
    std::map<std::string, std::function<std::optional<Value>()>> m_readers;
    std::map<std::string, std::function<void(const Value&)>> m_writers;
};

}  // namespace isolab::plugin
