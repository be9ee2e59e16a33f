#include "DicomInfoPanel.h"

#include <QCheckBox>
#include <QHeaderView>
#include <QSignalBlocker>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <map>

#include "core/PatientInfo.h"

namespace isolab::app {

DicomInfoPanel::DicomInfoPanel(QWidget* parent) : QDockWidget(tr("DICOM info"), parent) {
    setObjectName(QStringLiteral("DicomInfoPanel"));
    auto* body = new QWidget(this);
    auto* column = new QVBoxLayout(body);
    m_hide = new QCheckBox(tr("Hide patient details (name, ID, birth date)"), body);
    m_hide->setToolTip(tr("Also hides them in the window title, the view overlays, screenshots and saved sessions"));
    column->addWidget(m_hide);
    m_tree = new QTreeWidget(body);
    m_tree->setColumnCount(2);
    m_tree->setHeaderLabels({tr("Field"), tr("Value")});
    m_tree->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    m_tree->setRootIsDecorated(true);
    column->addWidget(m_tree, 1);
    setWidget(body);
    connect(m_hide, &QCheckBox::toggled, this, &DicomInfoPanel::hidePatientToggled);
    setData(nullptr, false);
}

void DicomInfoPanel::setData(const LoadedData* loaded, bool hidePatient) {
    {
        const QSignalBlocker block(m_hide);
        m_hide->setChecked(hidePatient);
    }
    m_tree->clear();
    const auto rows = loaded ? dicomInfoRows(*loaded, hidePatient) : std::vector<InfoRow>{};
    if (rows.empty()) {
        new QTreeWidgetItem(m_tree, {loaded ? tr("No DICOM tags (not a DICOM series)") : tr("No data"), QString()});
        return;
    }
    std::map<std::string, QTreeWidgetItem*> groups;
    for (const auto& row : rows) {
        auto& group = groups[row.group];
        if (!group) {
            group = new QTreeWidgetItem(m_tree, {QString::fromStdString(row.group), QString()});
            group->setExpanded(true);
        }
        auto* item = new QTreeWidgetItem(group, {QString::fromStdString(row.field), QString::fromStdString(row.value)});
        item->setToolTip(1, item->text(1));
    }
}

QString DicomInfoPanel::shownText() const {
    QStringList lines;
    for (int g = 0; g < m_tree->topLevelItemCount(); ++g) {
        const auto* group = m_tree->topLevelItem(g);
        if (group->childCount() == 0) lines << group->text(0);
        for (int i = 0; i < group->childCount(); ++i)
            lines << QStringLiteral("%1 / %2: %3").arg(group->text(0), group->child(i)->text(0), group->child(i)->text(1));
    }
    return lines.join('\n');
}

}  // namespace isolab::app
