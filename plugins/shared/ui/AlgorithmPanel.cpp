// The shared algorithm panel (AlgorithmPanel.h).
#include "isolab/spec/AlgorithmPanel.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>

#include "isolab/plugin/ui/ParameterForm.h"

namespace isolab::spec {

using namespace plugin;

namespace {
constexpr int kLiveDelayMs = 300;  ///< after the last change, so typing or dragging does not run each step
}  // namespace

AlgorithmPanel::AlgorithmPanel(PanelHost& host, const Algorithm& algorithm, QWidget* parent, bool livePreview)
    : QWidget(parent), m_host(host), m_algorithmId(algorithm.info().id) {
    auto* layout = new QVBoxLayout(this);
    auto* summary = new QLabel(QString::fromStdString(algorithm.info().summary), this);
    summary->setWordWrap(true);
    m_form = new ParameterForm(algorithm.parameters(), this);
    m_form->setScene([&host] { return host.scene(); });
    auto* buttons = new QHBoxLayout;
    auto* previewButton = new QPushButton(tr("Preview"), this);
    previewButton->setObjectName("preview");
    previewButton->setToolTip(tr("Add the result to the scene (shown in the 3D view) without writing a file"));
    auto* runButton = new QPushButton(tr("Run"), this);
    runButton->setObjectName("run");
    m_live = new QCheckBox(tr("Live preview"), this);
    m_live->setObjectName("livePreview");
    m_live->setToolTip(tr("Preview again shortly after every change of the parameters"));
    m_live->setChecked(livePreview);
    m_liveTimer = new QTimer(this);
    m_liveTimer->setSingleShot(true);
    m_liveTimer->setInterval(kLiveDelayMs);
    buttons->addWidget(m_live);
    buttons->addWidget(previewButton);
    buttons->addWidget(runButton);
    m_status = new QLabel(this);
    m_status->setObjectName("status");
    m_status->setWordWrap(true);
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(summary);
    layout->addWidget(m_form);
    layout->addLayout(buttons);
    layout->addWidget(m_status);
    layout->addStretch(1);
    connect(runButton, &QPushButton::clicked, this, &AlgorithmPanel::run);
    connect(previewButton, &QPushButton::clicked, this, &AlgorithmPanel::preview);
    connect(m_form, &ParameterForm::changed, this, [this] {
        if (m_live->isChecked()) m_liveTimer->start();
    });
    connect(m_live, &QCheckBox::toggled, this, [this](bool on) {
        if (on) m_liveTimer->start();
    });
    connect(m_liveTimer, &QTimer::timeout, this, &AlgorithmPanel::livePreview);
    // Preview adds the result to the scene: only for algorithms that can (an "add-to-scene" switch).
    if (!findParameter(algorithm.parameters(), "add-to-scene")) {
        previewButton->hide();
        m_live->setChecked(false);
        m_live->hide();
    }
}

void AlgorithmPanel::livePreview() {
    if (!m_live->isChecked()) return;
    if (m_host.busy()) {  // a run is going on: try again when it may be over
        m_liveTimer->start();
        return;
    }
    runWith(previewValues(), true);
}

void AlgorithmPanel::run() { runWith(m_form->values()); }

void AlgorithmPanel::preview() { runWith(previewValues()); }

ParameterValues AlgorithmPanel::previewValues() const {
    ParameterValues values = m_form->values();
    values.erase("output");
    values.set("add-to-scene", true);
    return values;
}

void AlgorithmPanel::runWith(ParameterValues values, bool quiet) {
    auto result = quiet ? m_host.runQuietly(m_algorithmId, values) : m_host.run(m_algorithmId, values);
    if (!result) {
        QString text;
        for (const auto& d : result.diagnostics()) text += QString::fromStdString(d.text()) + "\n";
        m_status->setText(tr("Failed:\n%1").arg(text.trimmed()));
        return;
    }
    QString text;
    for (const auto& [key, value] : *result) text += QString::fromStdString(key + ": " + formatValue(value)) + "\n";
    m_status->setText(text.trimmed());
}

QWidget* AlgorithmPanelFactory::createPanel(PanelHost& host, QWidget* parent) const {
    const Algorithm* algorithm = host.registry().algorithm(m_id);
    if (!algorithm) return nullptr;  // the compute module is not loaded
    return new AlgorithmPanel(host, *algorithm, parent, m_livePreview);
}

}  // namespace isolab::spec
