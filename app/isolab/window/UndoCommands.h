#pragma once
/// @file UndoCommands.h
/// @brief The undoable edits of the document (QUndoStack): surfaces (add, remove, level, colour,
/// opacity, visibility), window/level and measurements. Each command holds the values both ways
/// (meshes shared), so undo and redo never recompute.

#include <QUndoCommand>

#include "core/Document.h"

namespace isolab::app {

class AddSurfaceCommand : public QUndoCommand {
public:
    AddSurfaceCommand(Document& document, SurfaceLayer layer);
    void redo() override;
    void undo() override;

private:
    Document& m_document;
    SurfaceLayer m_layer;
    int m_index = -1;
};

class RemoveSurfaceCommand : public QUndoCommand {
public:
    RemoveSurfaceCommand(Document& document, int id);
    void redo() override;
    void undo() override;

private:
    Document& m_document;
    int m_id;
    SurfaceLayer m_layer;
    int m_index = -1;
};

/// Replaces a layer's settings. Consecutive level changes of one layer (a slider drag) merge into one step.
class ChangeSurfaceCommand : public QUndoCommand {
public:
    enum class What { Level, Appearance, PostProcessing };
    ChangeSurfaceCommand(Document& document, SurfaceLayer before, SurfaceLayer after, What what);
    void redo() override;
    void undo() override;
    int id() const override { return 1001; }
    bool mergeWith(const QUndoCommand* other) override;

private:
    Document& m_document;
    SurfaceLayer m_before, m_after;
    What m_what;
};

class WindowLevelCommand : public QUndoCommand {
public:
    WindowLevelCommand(Document& document, WindowLevel before, WindowLevel after, const QString& text);
    void redo() override;
    void undo() override;

private:
    Document& m_document;
    WindowLevel m_before, m_after;
};

class AddMeasurementCommand : public QUndoCommand {
public:
    AddMeasurementCommand(Document& document, Measurement m);
    void redo() override;
    void undo() override;

private:
    Document& m_document;
    Measurement m_measurement;
    int m_index = -1;
};

class RemoveMeasurementCommand : public QUndoCommand {
public:
    RemoveMeasurementCommand(Document& document, int id);
    void redo() override;
    void undo() override;

private:
    Document& m_document;
    int m_id;
    Measurement m_measurement;
    int m_index = -1;
};

}  // namespace isolab::app
