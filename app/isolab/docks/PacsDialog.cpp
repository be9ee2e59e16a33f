#include "docks/PacsDialog.h"

#include <algorithm>
#include <filesystem>

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QSplitter>
#include <QStandardPaths>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace isolab::app {

namespace {

std::string text(const QString& s) { return s.trimmed().toStdString(); }
QString qtext(const std::string& s) { return QString::fromStdString(s); }
QString countText(int count) { return count < 0 ? QString() : QString::number(count); }

volume::DicomNode dicomNodeOf(const PacsNode& node) {
    volume::DicomNode d;
    d.host = text(node.host);
    d.port = node.port;
    d.calledAeTitle = text(node.calledAeTitle);
    d.callingAeTitle = text(node.callingAeTitle);
    return d;
}

volume::DicomWebServer webServerOf(const PacsNode& node) {
    volume::DicomWebServer server;
    server.url = text(node.url);
    return server;
}

}  // namespace

std::vector<PacsNode> loadPacsNodes() {
    QSettings settings;
    std::vector<PacsNode> nodes;
    const int count = settings.beginReadArray(QStringLiteral("pacs/nodes"));
    for (int i = 0; i < count; ++i) {
        settings.setArrayIndex(i);
        PacsNode n;
        n.name = settings.value(QStringLiteral("name")).toString();
        n.protocol = settings.value(QStringLiteral("protocol"), n.protocol).toString();
        n.host = settings.value(QStringLiteral("host"), n.host).toString();
        n.port = settings.value(QStringLiteral("port"), n.port).toInt();
        n.calledAeTitle = settings.value(QStringLiteral("called_aet"), n.calledAeTitle).toString();
        n.callingAeTitle = settings.value(QStringLiteral("calling_aet"), n.callingAeTitle).toString();
        n.receivePort = settings.value(QStringLiteral("receive_port"), n.receivePort).toInt();
        n.url = settings.value(QStringLiteral("url")).toString();
        if (!n.name.isEmpty()) nodes.push_back(n);
    }
    settings.endArray();
    return nodes;
}

void savePacsNodes(const std::vector<PacsNode>& nodes) {
    QSettings settings;
    settings.remove(QStringLiteral("pacs/nodes"));
    settings.beginWriteArray(QStringLiteral("pacs/nodes"), static_cast<int>(nodes.size()));
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
        settings.setArrayIndex(i);
        const PacsNode& n = nodes[static_cast<std::size_t>(i)];
        settings.setValue(QStringLiteral("name"), n.name);
        settings.setValue(QStringLiteral("protocol"), n.protocol);
        settings.setValue(QStringLiteral("host"), n.host);
        settings.setValue(QStringLiteral("port"), n.port);
        settings.setValue(QStringLiteral("called_aet"), n.calledAeTitle);
        settings.setValue(QStringLiteral("calling_aet"), n.callingAeTitle);
        settings.setValue(QStringLiteral("receive_port"), n.receivePort);
        settings.setValue(QStringLiteral("url"), n.url);
    }
    settings.endArray();
}

PacsDialog::PacsDialog(QWidget* parent) : QDialog(parent) {
    setWindowTitle(tr("Open from PACS"));
    m_cacheFolder = QDir(QStandardPaths::writableLocation(QStandardPaths::CacheLocation)).filePath(QStringLiteral("pacs"));
    m_nodes = loadPacsNodes();
    buildUi();
    for (const auto& n : m_nodes) m_nodeCombo->addItem(n.name);
    if (!m_nodes.empty()) showNode(0);
    protocolChanged();
}

PacsDialog::~PacsDialog() {
    m_cancel = true;  // the network call returns; m_job (destroyed first) waits for it
}

void PacsDialog::buildUi() {
    auto* layout = new QVBoxLayout(this);
    auto* nodeBox = new QGroupBox(tr("Node"), this);
    auto* form = new QFormLayout(nodeBox);
    auto* nodeRow = new QHBoxLayout;
    m_nodeCombo = new QComboBox(nodeBox);
    auto* save = new QPushButton(tr("Save node"), nodeBox);
    auto* remove = new QPushButton(tr("Remove"), nodeBox);
    nodeRow->addWidget(m_nodeCombo, 1);
    nodeRow->addWidget(save);
    nodeRow->addWidget(remove);
    form->addRow(tr("Saved nodes"), nodeRow);
    m_name = new QLineEdit(nodeBox);
    m_protocol = new QComboBox(nodeBox);
    m_protocol->addItems({QStringLiteral("C-GET"), QStringLiteral("C-MOVE"), QStringLiteral("DICOMweb")});
    m_host = new QLineEdit(QStringLiteral("localhost"), nodeBox);
    m_port = new QSpinBox(nodeBox);
    m_port->setRange(1, 65535);
    m_port->setValue(104);
    m_calledAe = new QLineEdit(QStringLiteral("ANY-SCP"), nodeBox);
    m_callingAe = new QLineEdit(QStringLiteral("ISOLAB"), nodeBox);
    for (QLineEdit* ae : {m_calledAe, m_callingAe}) ae->setMaxLength(16);
    m_receivePort = new QSpinBox(nodeBox);
    m_receivePort->setRange(1, 65535);
    m_receivePort->setValue(11112);
    m_url = new QLineEdit(nodeBox);
    m_url->setPlaceholderText(QStringLiteral("http://host:8042/dicom-web"));
    form->addRow(tr("Name"), m_name);
    form->addRow(tr("Protocol"), m_protocol);
    form->addRow(tr("Host"), m_host);
    form->addRow(tr("Port"), m_port);
    form->addRow(tr("Called AE title"), m_calledAe);
    form->addRow(tr("Calling AE title"), m_callingAe);
    form->addRow(tr("Receive port (C-MOVE)"), m_receivePort);
    form->addRow(tr("DICOMweb URL"), m_url);
    layout->addWidget(nodeBox);

    auto* searchRow = new QHBoxLayout;
    m_patientId = new QLineEdit(this);
    m_patientId->setPlaceholderText(tr("Patient ID"));
    m_patientName = new QLineEdit(this);
    m_patientName->setPlaceholderText(tr("Patient name (wildcards * ?)"));
    m_studyDate = new QLineEdit(this);
    m_studyDate->setPlaceholderText(tr("Study date YYYYMMDD[-YYYYMMDD]"));
    m_searchButton = new QPushButton(tr("Search"), this);
    m_searchButton->setDefault(true);
    for (QWidget* w : std::initializer_list<QWidget*>{m_patientId, m_patientName, m_studyDate, m_searchButton}) searchRow->addWidget(w);
    layout->addLayout(searchRow);

    auto* split = new QSplitter(Qt::Vertical, this);
    m_studies = new QTreeWidget(split);
    m_studies->setHeaderLabels({tr("Patient"), tr("ID"), tr("Date"), tr("Study"), tr("Modalities"), tr("Series"), tr("Study UID")});
    m_studies->setObjectName(QStringLiteral("studies"));
    m_series = new QTreeWidget(split);
    m_series->setObjectName(QStringLiteral("series"));
    m_series->setHeaderLabels({tr("#"), tr("Modality"), tr("Series"), tr("Images"), tr("Series UID")});
    for (QTreeWidget* tree : {m_studies, m_series}) {
        tree->setRootIsDecorated(false);
        tree->setSelectionMode(QAbstractItemView::SingleSelection);
        tree->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
    }
    layout->addWidget(split, 1);

    auto* bottom = new QHBoxLayout;
    m_progress = new QProgressBar(this);
    m_progress->setRange(0, 1000);
    m_progress->setVisible(false);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("status"));
    m_status->setWordWrap(true);
    m_retrieveButton = new QPushButton(tr("Retrieve and open"), this);
    m_retrieveButton->setEnabled(false);
    m_cancelButton = new QPushButton(tr("Cancel"), this);
    m_cancelButton->setEnabled(false);
    auto* close = new QPushButton(tr("Close"), this);
    bottom->addWidget(m_status, 1);
    bottom->addWidget(m_progress);
    bottom->addWidget(m_retrieveButton);
    bottom->addWidget(m_cancelButton);
    bottom->addWidget(close);
    layout->addLayout(bottom);
    resize(900, 650);

    connect(m_nodeCombo, qOverload<int>(&QComboBox::activated), this, &PacsDialog::showNode);
    connect(save, &QPushButton::clicked, this, &PacsDialog::saveNode);
    connect(remove, &QPushButton::clicked, this, &PacsDialog::removeNode);
    connect(m_protocol, qOverload<int>(&QComboBox::currentIndexChanged), this, &PacsDialog::protocolChanged);
    connect(m_searchButton, &QPushButton::clicked, this, &PacsDialog::search);
    connect(m_studies, &QTreeWidget::itemSelectionChanged, this, &PacsDialog::studySelected);
    connect(m_series, &QTreeWidget::itemSelectionChanged, this, [this] { m_retrieveButton->setEnabled(!busy() && !m_series->selectedItems().isEmpty()); });
    connect(m_series, &QTreeWidget::itemDoubleClicked, this, &PacsDialog::retrieveSelected);
    connect(m_retrieveButton, &QPushButton::clicked, this, &PacsDialog::retrieveSelected);
    connect(m_cancelButton, &QPushButton::clicked, this, &PacsDialog::cancel);
    connect(close, &QPushButton::clicked, this, &QDialog::reject);
}

PacsNode PacsDialog::currentNode() const {
    PacsNode n;
    n.name = m_name->text().trimmed();
    n.protocol = m_protocol->currentText();
    n.host = m_host->text().trimmed();
    n.port = m_port->value();
    n.calledAeTitle = m_calledAe->text().trimmed();
    n.callingAeTitle = m_callingAe->text().trimmed();
    n.receivePort = m_receivePort->value();
    n.url = m_url->text().trimmed();
    return n;
}

void PacsDialog::setCurrentNode(const PacsNode& n) {
    m_name->setText(n.name);
    m_protocol->setCurrentText(n.protocol);
    m_host->setText(n.host);
    m_port->setValue(n.port);
    m_calledAe->setText(n.calledAeTitle);
    m_callingAe->setText(n.callingAeTitle);
    m_receivePort->setValue(n.receivePort);
    m_url->setText(n.url);
    protocolChanged();
}

void PacsDialog::showNode(int index) {
    if (index >= 0 && index < static_cast<int>(m_nodes.size())) setCurrentNode(m_nodes[static_cast<std::size_t>(index)]);
}

void PacsDialog::saveNode() {
    PacsNode n = currentNode();
    if (n.name.isEmpty()) n.name = n.protocol == QStringLiteral("DICOMweb") ? n.url : n.calledAeTitle + QStringLiteral("@") + n.host;
    m_name->setText(n.name);
    auto it = std::find_if(m_nodes.begin(), m_nodes.end(), [&](const PacsNode& e) { return e.name == n.name; });
    if (it != m_nodes.end()) *it = n;
    else {
        m_nodes.push_back(n);
        m_nodeCombo->addItem(n.name);
    }
    m_nodeCombo->setCurrentText(n.name);
    savePacsNodes(m_nodes);
    m_status->setText(tr("Node '%1' saved").arg(n.name));
}

void PacsDialog::removeNode() {
    const int index = m_nodeCombo->currentIndex();
    if (index < 0 || index >= static_cast<int>(m_nodes.size())) return;
    m_nodes.erase(m_nodes.begin() + index);
    m_nodeCombo->removeItem(index);
    savePacsNodes(m_nodes);
}

void PacsDialog::protocolChanged() {
    const QString protocol = m_protocol->currentText();
    const bool web = protocol == QStringLiteral("DICOMweb");
    for (QWidget* w : std::initializer_list<QWidget*>{m_host, m_port, m_calledAe, m_callingAe}) w->setEnabled(!web);
    m_receivePort->setEnabled(protocol == QStringLiteral("C-MOVE"));
    m_url->setEnabled(web);
}

volume::NetworkOptions PacsDialog::networkOptions() {
    volume::NetworkOptions options;
    options.timeoutSeconds = 30;
    options.cancel = &m_cancel;
    options.progress = [this](double fraction, const char*) {
        QMetaObject::invokeMethod(this, [this, fraction] { m_progress->setValue(static_cast<int>(fraction * 1000)); }, Qt::QueuedConnection);
        return !m_cancel.load();
    };
    return options;
}

void PacsDialog::setBusy(bool busy) {
    m_progress->setVisible(busy);
    m_progress->setValue(0);
    m_cancelButton->setEnabled(busy);
    m_searchButton->setEnabled(!busy);
    m_retrieveButton->setEnabled(!busy && !m_series->selectedItems().isEmpty());
}

void PacsDialog::startJob(const QString& what, std::function<std::pair<QString, std::function<void()>>()> work) {
    if (busy()) return;
    m_cancel = false;
    setBusy(true);
    m_status->setText(what);
    // The app's worker (BackgroundJob): the Finish runs on the GUI thread; Cancel goes through
    // m_cancel, which the network calls watch, so a cancelled call still reports.
    m_job.start(what, [this, work = std::move(work)](JobContext&) -> BackgroundJob::Finish {
        auto [error, then] = work();
        return [this, error = error, then = then] { jobDone(error, then); };
    });
}

void PacsDialog::jobDone(const QString& error, const std::function<void()>& then) {
    setBusy(false);
    if (!error.isEmpty()) {
        m_status->setText(error);
        emit finished(false);
        return;
    }
    if (then) then();
    emit finished(true);
}

void PacsDialog::search() {
    const PacsNode node = currentNode();
    volume::DicomQuery query;
    query.patientId = text(m_patientId->text());
    query.patientName = text(m_patientName->text());
    query.studyDate = text(m_studyDate->text());
    const auto options = networkOptions();
    m_studies->clear();
    m_series->clear();
    startJob(tr("Searching…"), [this, node, query, options]() -> std::pair<QString, std::function<void()>> {
        auto studies = node.protocol == QStringLiteral("DICOMweb") ? volume::qidoStudies(webServerOf(node), query, options)
                                                                   : volume::findStudies(dicomNodeOf(node), query, options);
        if (!studies) return {qtext(studies.errorText()), {}};
        return {QString(), [this, list = *studies] {
                    for (const auto& s : list) {
                        auto* item = new QTreeWidgetItem(m_studies, {qtext(s.patientName), qtext(s.patientId), qtext(s.studyDate), qtext(s.studyDescription),
                                                                     QString(), countText(s.seriesCount), qtext(s.studyUid)});
                        QStringList modalities;
                        for (const auto& m : s.modalities) modalities << qtext(m);
                        item->setText(4, modalities.join(QStringLiteral(", ")));
                    }
                    m_status->setText(tr("%n studies", nullptr, static_cast<int>(list.size())));
                }};
    });
}

void PacsDialog::studySelected() {
    const auto selected = m_studies->selectedItems();
    m_series->clear();
    if (selected.isEmpty() || busy()) return;
    const PacsNode node = currentNode();
    volume::DicomQuery query;
    query.studyUid = text(selected.front()->text(6));
    const auto options = networkOptions();
    startJob(tr("Listing the series…"), [this, node, query, options]() -> std::pair<QString, std::function<void()>> {
        auto series = node.protocol == QStringLiteral("DICOMweb") ? volume::qidoSeries(webServerOf(node), query, options)
                                                                  : volume::findSeries(dicomNodeOf(node), query, options);
        if (!series) return {qtext(series.errorText()), {}};
        return {QString(), [this, list = *series] {
                    for (const auto& s : list) {
                        auto* item = new QTreeWidgetItem(m_series, {countText(s.seriesNumber), qtext(s.modality), qtext(s.seriesDescription),
                                                                    countText(s.instanceCount), qtext(s.seriesUid)});
                        item->setData(0, Qt::UserRole, qtext(s.studyUid));
                    }
                    m_status->setText(tr("%n series", nullptr, static_cast<int>(list.size())));
                }};
    });
}

void PacsDialog::retrieveSelected() {
    const auto selected = m_series->selectedItems();
    if (selected.isEmpty() || busy()) return;
    const PacsNode node = currentNode();
    const std::string seriesUid = text(selected.front()->text(4));
    const std::string studyUid = text(selected.front()->data(0, Qt::UserRole).toString());
    const std::filesystem::path destination = m_cacheFolder.toStdString();
    const auto options = networkOptions();
    startJob(tr("Retrieving…"), [this, node, studyUid, seriesUid, destination, options]() -> std::pair<QString, std::function<void()>> {
        Result<volume::RetrievedSeries> got = Result<volume::RetrievedSeries>::failure("unknown protocol");
        if (node.protocol == QStringLiteral("DICOMweb")) got = volume::wadoSeries(webServerOf(node), studyUid, seriesUid, destination, options);
        else if (node.protocol == QStringLiteral("C-MOVE"))
            got = volume::moveSeries(dicomNodeOf(node), studyUid, seriesUid, {text(node.callingAeTitle), node.receivePort}, destination, options);
        else got = volume::getSeries(dicomNodeOf(node), studyUid, seriesUid, destination, options);
        if (!got) return {qtext(got.errorText()), {}};
        const QString folder = QString::fromStdString(got->folder.string());
        const int files = static_cast<int>(got->files.size());
        return {QString(), [this, folder, files] {
                    m_status->setText(tr("%n images retrieved into %1", nullptr, files).arg(folder));
                    emit seriesRetrieved(folder);
                    accept();
                }};
    });
}

void PacsDialog::cancel() {
    m_cancel = true;
    m_status->setText(tr("Cancelling…"));
}

}  // namespace isolab::app
