#pragma once
/// @file EditorDockBody.h
/// @brief What the node editor docks (Spline, Subdivision, Pose) are made of: a word-wrapped hint
/// shown while no node is edited, and below it the form, hidden until a node is, whose first row
/// is the edited node's summary; a red status line for the form's last row. The dock adds its own
/// rows between, then the status, and shows the form when it edits a node.

#include <QDockWidget>
#include <QFormLayout>
#include <QLabel>
#include <QVBoxLayout>

namespace isolab::app {

struct EditorDockBody {
    QWidget* content = nullptr;
    QVBoxLayout* layout = nullptr;
    QLabel* hint = nullptr;
    QWidget* form = nullptr;
    QFormLayout* formLayout = nullptr;
    QLabel* summary = nullptr;  ///< the form's first row
    QLabel* status = nullptr;   ///< for the form's last row (not added)
};

/// Makes the body and sets it as @p dock's widget; @p name prefixes the object names
/// ("<name>Summary", "<name>Status") that tests find the labels by.
inline EditorDockBody makeEditorDockBody(QDockWidget* dock, const QString& hint, const QString& name) {
    EditorDockBody b;
    b.content = new QWidget(dock);
    b.layout = new QVBoxLayout(b.content);
    b.layout->setContentsMargins(4, 4, 4, 4);
    b.hint = new QLabel(hint, b.content);
    b.hint->setWordWrap(true);
    b.form = new QWidget(b.content);
    b.formLayout = new QFormLayout(b.form);
    b.formLayout->setContentsMargins(0, 0, 0, 0);
    b.summary = new QLabel(b.form);
    b.summary->setObjectName(name + "Summary");
    b.summary->setWordWrap(true);
    b.formLayout->addRow(b.summary);
    b.status = new QLabel(b.form);
    b.status->setObjectName(name + "Status");
    b.status->setWordWrap(true);
    b.status->setStyleSheet("color: #d04030");
    b.layout->addWidget(b.hint);
    b.layout->addWidget(b.form, 1);
    b.form->hide();
    dock->setWidget(b.content);
    return b;
}

}  // namespace isolab::app
