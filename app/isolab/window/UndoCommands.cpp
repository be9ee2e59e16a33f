#include "UndoCommands.h"

#include <QCoreApplication>

namespace isolab::app {

namespace {
QString tr(const char* text) { return QCoreApplication::translate("UndoCommands", text); }
}  // namespace

AddSurfaceCommand::AddSurfaceCommand(Document& document, SurfaceLayer layer)
    : m_document(document), m_layer(std::move(layer)) {
    setText(tr("Add surface %1").arg(QString::fromStdString(m_layer.name)));
}
void AddSurfaceCommand::redo() { m_layer.id = m_document.addSurface(m_layer, m_index); }
void AddSurfaceCommand::undo() {
    if (auto removed = m_document.removeSurface(m_layer.id)) m_index = removed->second;
}

RemoveSurfaceCommand::RemoveSurfaceCommand(Document& document, int id) : m_document(document), m_id(id) {
    const auto* layer = document.findSurface(id);
    setText(tr("Remove surface %1").arg(layer ? QString::fromStdString(layer->name) : QString()));
}
void RemoveSurfaceCommand::redo() {
    if (auto removed = m_document.removeSurface(m_id)) {
        m_layer = std::move(removed->first);
        m_index = removed->second;
    }
}
void RemoveSurfaceCommand::undo() { m_document.addSurface(m_layer, m_index); }

ChangeSurfaceCommand::ChangeSurfaceCommand(Document& document, SurfaceLayer before, SurfaceLayer after, What what)
    : m_document(document), m_before(std::move(before)), m_after(std::move(after)), m_what(what) {
    setText(what == What::Level            ? tr("Surface level %1").arg(m_after.level)
            : what == What::PostProcessing ? tr("Surface smoothing/decimation")
                                           : tr("Surface appearance"));
}
void ChangeSurfaceCommand::redo() { m_document.replaceSurface(m_after); }
void ChangeSurfaceCommand::undo() { m_document.replaceSurface(m_before); }
bool ChangeSurfaceCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = static_cast<const ChangeSurfaceCommand*>(other);
    if (o->m_what != What::Level || m_what != What::Level || o->m_after.id != m_after.id) return false;
    m_after = o->m_after;
    setText(tr("Surface level %1").arg(m_after.level));
    return true;
}

WindowLevelCommand::WindowLevelCommand(Document& document, WindowLevel before, WindowLevel after, const QString& text)
    : m_document(document), m_before(before), m_after(after) {
    setText(text);
}
void WindowLevelCommand::redo() { m_document.setWindowLevel(m_after); }
void WindowLevelCommand::undo() { m_document.setWindowLevel(m_before); }

AddMeasurementCommand::AddMeasurementCommand(Document& document, Measurement m) : m_document(document), m_measurement(std::move(m)) {
    setText(tr("Add measurement %1").arg(QString::fromStdString(m_measurement.text())));
}
void AddMeasurementCommand::redo() { m_measurement.id = m_document.addMeasurement(m_measurement, m_index); }
void AddMeasurementCommand::undo() {
    if (auto removed = m_document.removeMeasurement(m_measurement.id)) m_index = removed->second;
}

RemoveMeasurementCommand::RemoveMeasurementCommand(Document& document, int id) : m_document(document), m_id(id) {
    setText(tr("Delete measurement"));
}
void RemoveMeasurementCommand::redo() {
    if (auto removed = m_document.removeMeasurement(m_id)) {
        m_measurement = std::move(removed->first);
        m_index = removed->second;
    }
}
void RemoveMeasurementCommand::undo() { m_document.addMeasurement(m_measurement, m_index); }

}  // namespace isolab::app
