#include "MeasurementPanel.h"

#include <QHBoxLayout>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

namespace isolab::app {

MeasurementPanel::MeasurementPanel(QWidget* parent) : QDockWidget(tr("Measurements"), parent) {
    setObjectName(QStringLiteral("MeasurementPanel"));
    auto* body = new QWidget(this);
    auto* column = new QVBoxLayout(body);
    auto* tools = new QHBoxLayout();
    auto* distance = new QPushButton(tr("Distance"), body);
    auto* angle = new QPushButton(tr("Angle"), body);
    distance->setToolTip(tr("Click two points on a slice (M)"));
    angle->setToolTip(tr("Click three points on a slice, the vertex second (G)"));
    connect(distance, &QPushButton::clicked, this, [this] { emit toolRequested(1); });
    connect(angle, &QPushButton::clicked, this, [this] { emit toolRequested(2); });
    tools->addWidget(distance);
    tools->addWidget(angle);
    column->addLayout(tools);
    m_list = new QListWidget(body);
    column->addWidget(m_list, 1);
    m_delete = new QPushButton(tr("Delete"), body);
    m_delete->setShortcut(QKeySequence::Delete);
    connect(m_delete, &QPushButton::clicked, this, [this] {
        const int row = m_list->currentRow();
        if (row >= 0 && row < static_cast<int>(m_measurements.size())) emit deleteRequested(m_measurements[static_cast<std::size_t>(row)].id);
    });
    column->addWidget(m_delete);
    setWidget(body);
    setMeasurements({});
}

void MeasurementPanel::setMeasurements(const std::vector<Measurement>& measurements) {
    m_measurements = measurements;
    const int row = m_list->currentRow();
    m_list->clear();
    m_list->addItems(rows());
    if (!measurements.empty()) m_list->setCurrentRow(std::clamp(row, 0, static_cast<int>(measurements.size()) - 1));
    m_delete->setEnabled(!measurements.empty());
}

QStringList MeasurementPanel::rows() const {
    QStringList rows;
    int n = 1;
    for (const auto& m : m_measurements)
        rows << QStringLiteral("%1  %2  %3")
                    .arg(n++)
                    .arg(m.kind == Measurement::Kind::Distance ? tr("distance") : tr("angle"))
                    .arg(QString::fromStdString(m.text()));
    return rows;
}

}  // namespace isolab::app
