#pragma once
/// @file ParameterForm.h
/// @brief A form generated from a ParameterSpec table (GUI/CLI parity: the same table makes the
/// CLI options): a check box, spin box, combo box, line edit or file chooser per parameter, with
/// ranges, units as suffixes, defaults and help as tooltips. A node reference is a node picker:
/// the document's nodes of the parameter's node type (ParameterSpec::nodeType; any type when
/// empty), by describeNode, with "(none)" first when the parameter is optional.

#include <QWidget>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/Scene.h"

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
    /// Where the node pickers find the document (nullptr from it: no document). Read now and each
    /// time a picker opens, so nodes added later are offered; without it a picker offers only the
    /// node its value names.
    void setScene(std::function<const Scene*()> scene);

signals:
    void changed();

private:
    std::vector<ParameterSpec> m_specs;
    std::map<std::string, QWidget*> m_editors;
    std::map<std::string, std::function<std::optional<Value>()>> m_readers;
    std::map<std::string, std::function<void(const Value&)>> m_writers;
};

}  // namespace isolab::plugin
