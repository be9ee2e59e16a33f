#pragma once
/// @file PluginPanelsDetail.h
/// @brief Internal to the PluginPanels*.cpp files: how a panel run is recorded on its node, the
/// diagnostics as text, and the undo step of a scene command.

#include <QString>
#include <QUndoCommand>

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "PluginPanels.h"
#include "isolab/plugin/Command.h"

namespace isolab::app {

namespace detail {

inline QString diagnosticsText(const std::vector<Diagnostic>& diagnostics) {
    QString text;
    for (const auto& d : diagnostics) text += QString::fromStdString(d.text()) + "\n";
    return text.trimmed();
}

// How a panel run made a node (docs/plugin-guide.md, "Re-editing scene nodes").
constexpr const char* kAlgorithmProperty = "algorithm";
constexpr const char* kParametersProperty = "parameters";

inline std::string textProperty(const plugin::Node& node, const char* key) {
    const plugin::Value* v = node.property(key);
    return v && std::holds_alternative<std::string>(*v) ? std::get<std::string>(*v) : std::string();
}

}  // namespace detail

using detail::diagnosticsText;
using detail::kAlgorithmProperty;
using detail::kParametersProperty;
using detail::textProperty;

/// A scene command on the window's undo stack (applied before the push, so a failure pushes
/// nothing); the 3-D view follows it.
class PluginPanels::SceneCommand : public QUndoCommand {
public:
    SceneCommand(PluginPanels& owner, std::unique_ptr<plugin::Command> command)
        : QUndoCommand(QString::fromStdString(command->text())), m_owner(owner), m_command(std::move(command)) {}
    void redo() override {
        if (m_applied) m_applied = false;
        else if (!m_command->redo(m_owner.m_scene)) return;  // cannot happen: it succeeded on this state before
        m_owner.syncModels();
    }
    void undo() override {
        m_command->undo(m_owner.m_scene);
        m_owner.syncModels();
    }

private:
    PluginPanels& m_owner;
    std::unique_ptr<plugin::Command> m_command;
    bool m_applied = true;
};

}  // namespace isolab::app
