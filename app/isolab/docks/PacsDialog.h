#pragma once
// File ▸ Open from PACS…: PACS nodes (AE title, host, port; or a DICOMweb URL) kept in QSettings,
// a study and series browser, and a retrieve with progress and cancel into a cache folder. The
// network work (libvolume's DicomNetwork.h) runs in a worker thread; the dialog only shows it.
#include <QDialog>
#include <QString>

#include <atomic>
#include <functional>
#include <vector>

#include "core/BackgroundJob.h"
#include "isolab/volume/DicomNetwork.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTreeWidget;

namespace isolab::app {

/// One configured node, as saved under "pacs/nodes" in QSettings.
struct PacsNode {
    QString name;
    QString protocol = QStringLiteral("C-GET");  ///< "C-GET", "C-MOVE" or "DICOMweb"
    QString host = QStringLiteral("localhost");
    int port = 104;
    QString calledAeTitle = QStringLiteral("ANY-SCP");
    QString callingAeTitle = QStringLiteral("ISOLAB");
    int receivePort = 11112;  ///< C-MOVE: our receiver's port (the PACS must know ISOLAB there)
    QString url;              ///< DICOMweb service root
};

/// The saved nodes and saving them (QSettings "pacs/nodes").
std::vector<PacsNode> loadPacsNodes();
void savePacsNodes(const std::vector<PacsNode>& nodes);

class PacsDialog : public QDialog {
    Q_OBJECT
public:
    explicit PacsDialog(QWidget* parent = nullptr);
    ~PacsDialog() override;  ///< cancels a running query or retrieve and waits for it

    /// Where retrieved series go (default: the user cache folder's "pacs").
    QString cacheFolder() const { return m_cacheFolder; }
    void setCacheFolder(const QString& folder) { m_cacheFolder = folder; }
    /// The node the fields describe now.
    PacsNode currentNode() const;
    void setCurrentNode(const PacsNode& node);
    /// Whether a query or retrieve is running.
    bool busy() const { return m_job.isRunning(); }

public slots:
    void search();           ///< studies matching the patient fields
    void retrieveSelected(); ///< the selected series into the cache folder
    void cancel();

signals:
    /// A series was retrieved completely into @p folder (the dialog then closes).
    void seriesRetrieved(const QString& folder);
    /// A query or retrieve ended (true: it succeeded); the status line says what happened.
    void finished(bool ok);

private:
    void buildUi();
    void showNode(int index);
    void saveNode();
    void removeNode();
    void protocolChanged();
    void studySelected();
    /// Runs @p work in the worker thread; @p work returns a message (empty: success) and the
    /// follow-up to run in the GUI thread.
    void startJob(const QString& what, std::function<std::pair<QString, std::function<void()>>()> work);
    void jobDone(const QString& error, const std::function<void()>& then);
    void setBusy(bool busy);
    volume::NetworkOptions networkOptions();

    std::vector<PacsNode> m_nodes;
    QString m_cacheFolder;
    QComboBox* m_nodeCombo = nullptr;
    QLineEdit* m_name = nullptr;
    QComboBox* m_protocol = nullptr;
    QLineEdit* m_host = nullptr;
    QSpinBox* m_port = nullptr;
    QLineEdit* m_calledAe = nullptr;
    QLineEdit* m_callingAe = nullptr;
    QSpinBox* m_receivePort = nullptr;
    QLineEdit* m_url = nullptr;
    QLineEdit* m_patientId = nullptr;
    QLineEdit* m_patientName = nullptr;
    QLineEdit* m_studyDate = nullptr;
    QTreeWidget* m_studies = nullptr;
    QTreeWidget* m_series = nullptr;
    QProgressBar* m_progress = nullptr;
    QLabel* m_status = nullptr;
    QPushButton* m_searchButton = nullptr;
    QPushButton* m_retrieveButton = nullptr;
    QPushButton* m_cancelButton = nullptr;

    std::atomic<bool> m_cancel{false};
    BackgroundJob m_job;  // last: destroyed (its thread joined) first
};

}  // namespace isolab::app
