// The Segmentation dock: its widgets, the segment list and statistics, the brush strokes. The tools
// that run on the worker thread are in SegmentEditorTools.cpp.
#include "docks/SegmentEditor.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

#include "docks/PluginPanels.h"
#include "views/SliceView.h"

namespace isolab::app {

namespace {

enum Column { kColour, kName, kLabel, kShown, kVolume, kMean, kMin, kMax, kColumns };

QString number(double x, int digits = 1) { return std::isfinite(x) ? QString::number(x, 'f', digits) : QStringLiteral("–"); }

}  // namespace

SegmentEditor::SegmentEditor(Document& document, PluginPanels& panels, std::array<SliceView*, 3> views, QWidget* parent)
    : QDockWidget(tr("Segmentation"), parent), m_document(document), m_panels(panels), m_views(views) {
    setObjectName(QStringLiteral("segmentationDock"));
    buildUi();
    connect(&m_document, &Document::labelMapChanged, this, &SegmentEditor::syncFromDocument);
    connect(&m_document, &Document::volumeChanged, this, &SegmentEditor::syncFromDocument);
    for (int i = 0; i < 3; ++i) {
        if (!m_views[static_cast<std::size_t>(i)]) continue;
        connect(m_views[static_cast<std::size_t>(i)], &SliceView::paintStroke, this,
                [this, i](const Vec3d& p, const Vec3d& n, int phase) { onPaintStroke(i, p, n, phase); });
        connect(m_views[static_cast<std::size_t>(i)], &SliceView::seedPicked, this, &SegmentEditor::onSeedPicked);
    }
    connect(&m_job, &BackgroundJob::progressChanged, this, [this](int permille, const QString& stage) {
        m_progress->setValue(permille);
        m_progress->setFormat(stage + QStringLiteral(" %p%"));
    });
    connect(&m_job, &BackgroundJob::started, this, [this](const QString& name) {
        m_progress->setValue(0);
        m_progress->setVisible(true);
        m_cancel->setVisible(true);
        setStatus(name + QStringLiteral("…"));
    });
    connect(&m_job, &BackgroundJob::finished, this, [this] {
        m_progress->setVisible(false);
        m_cancel->setVisible(false);
        if (!m_statsJob.isRunning()) emit idle();
    });
    connect(&m_job, &BackgroundJob::failed, this, [this](const QString& message) { setStatus(message); });
    connect(&m_statsJob, &BackgroundJob::finished, this, [this] {
        if (!m_job.isRunning()) emit idle();
    });
    syncFromDocument();
}

SegmentEditor::~SegmentEditor() = default;

void SegmentEditor::buildUi() {
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);

    auto* top = new QHBoxLayout();
    m_newButton = new QPushButton(tr("New segmentation"), body);
    m_newButton->setToolTip(tr("Adds a label map to the open volume (its geometry, one segment)"));
    connect(m_newButton, &QPushButton::clicked, this, [this] { newSegmentation(); });
    auto* add = new QPushButton(tr("Add segment"), body);
    connect(add, &QPushButton::clicked, this, [this] { addSegment(); });
    auto* remove = new QPushButton(tr("Remove"), body);
    remove->setToolTip(tr("Clears the current segment's voxels and removes it"));
    connect(remove, &QPushButton::clicked, this, [this] { removeSegment(); });
    top->addWidget(m_newButton);
    top->addWidget(add);
    top->addWidget(remove);
    layout->addLayout(top);

    m_table = new QTableWidget(0, kColumns, body);
    m_table->setHorizontalHeaderLabels({QString(), tr("Name"), tr("Label"), tr("Shown"), tr("Volume (ml)"), tr("Mean"), tr("Min"), tr("Max")});
    m_table->verticalHeader()->hide();
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_table->setMinimumHeight(120);
    connect(m_table, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (m_syncing || (item->column() != kName && item->column() != kShown)) return;
        auto segments = m_document.segments();
        const auto row = static_cast<std::size_t>(item->row());
        if (row >= segments.size()) return;
        if (item->column() == kName) segments[row].name = item->text().toStdString();
        else segments[row].visible = item->checkState() == Qt::Checked;
        pushSegments(segments, item->column() == kName ? tr("Rename segment") : tr("Show or hide segment"));
    });
    connect(m_table, &QTableWidget::cellDoubleClicked, this, [this](int row, int column) {
        if (column != kColour) return;
        auto segments = m_document.segments();
        if (row < 0 || static_cast<std::size_t>(row) >= segments.size()) return;
        auto& c = segments[static_cast<std::size_t>(row)].colour;
        const QColor chosen = QColorDialog::getColor(QColor::fromRgbF(c[0], c[1], c[2]), this, tr("Segment colour"));
        if (!chosen.isValid()) return;
        c = {chosen.redF(), chosen.greenF(), chosen.blueF()};
        pushSegments(segments, tr("Segment colour"));
    });
    layout->addWidget(m_table);

    auto* brush = new QGroupBox(tr("Brush"), body);
    auto* brushForm = new QFormLayout(brush);
    auto* brushButtons = new QHBoxLayout();
    m_paintButton = new QPushButton(tr("Paint"), brush);
    m_eraseButton = new QPushButton(tr("Erase"), brush);
    for (auto* b : {m_paintButton, m_eraseButton}) {
        b->setCheckable(true);
        brushButtons->addWidget(b);
    }
    connect(m_paintButton, &QPushButton::clicked, this, [this](bool on) { useBrush(on ? 0 : -1); });
    connect(m_eraseButton, &QPushButton::clicked, this, [this](bool on) { useBrush(on ? 1 : -1); });
    brushForm->addRow(brushButtons);
    m_radius = new QDoubleSpinBox(brush);
    m_radius->setRange(0.1, 200);
    m_radius->setValue(5);
    m_radius->setSuffix(tr(" mm"));
    connect(m_radius, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double r) {
        for (auto* v : m_views)
            if (v) v->setBrushRadiusMm(r);
    });
    brushForm->addRow(tr("Radius"), m_radius);
    m_ball = new QCheckBox(tr("3-D ball (else a disc in the slice)"), brush);
    brushForm->addRow(m_ball);
    m_onlyBackground = new QCheckBox(tr("Paint over background only"), brush);
    brushForm->addRow(m_onlyBackground);
    layout->addWidget(brush);

    auto* grow = new QGroupBox(tr("Threshold and region growing"), body);
    auto* growForm = new QFormLayout(grow);
    m_lower = new QDoubleSpinBox(grow);
    m_upper = new QDoubleSpinBox(grow);
    for (auto* s : {m_lower, m_upper}) {
        s->setRange(-1e9, 1e9);
        s->setDecimals(2);
    }
    m_lower->setValue(200);
    m_upper->setValue(3000);
    growForm->addRow(tr("Lower"), m_lower);
    growForm->addRow(tr("Upper"), m_upper);
    auto* threshold = new QPushButton(tr("Threshold"), grow);
    threshold->setToolTip(tr("Labels every voxel within [lower, upper]"));
    connect(threshold, &QPushButton::clicked, this, [this] { applyThreshold(); });
    m_growMethod = new QComboBox(grow);
    m_growMethod->addItems({tr("Connected threshold"), tr("Confidence connected")});
    m_seedButton = new QPushButton(tr("Grow from a click"), grow);
    m_seedButton->setCheckable(true);
    m_seedButton->setToolTip(tr("Click a seed in a slice view: the connected region within the interval (or the seed's confidence interval)"));
    connect(m_seedButton, &QPushButton::clicked, this, [this](bool on) { useBrush(on ? 2 : -1); });
    auto* growRow = new QHBoxLayout();
    growRow->addWidget(threshold);
    growRow->addWidget(m_growMethod);
    growRow->addWidget(m_seedButton);
    growForm->addRow(growRow);
    layout->addWidget(grow);

    auto* clean = new QGroupBox(tr("Clean up"), body);
    auto* cleanForm = new QFormLayout(clean);
    auto* largest = new QPushButton(tr("Keep largest island"), clean);
    connect(largest, &QPushButton::clicked, this, [this] { keepLargest(); });
    m_minVoxels = new QSpinBox(clean);
    m_minVoxels->setRange(1, 100000000);
    m_minVoxels->setValue(100);
    auto* small = new QPushButton(tr("Remove islands below"), clean);
    connect(small, &QPushButton::clicked, this, [this] { removeSmall(m_minVoxels->value()); });
    auto* islandRow = new QHBoxLayout();
    islandRow->addWidget(largest);
    islandRow->addWidget(small);
    islandRow->addWidget(m_minVoxels);
    cleanForm->addRow(islandRow);
    m_morphRadius = new QDoubleSpinBox(clean);
    m_morphRadius->setRange(0.1, 50);
    m_morphRadius->setValue(2);
    m_morphRadius->setSuffix(tr(" mm"));
    auto* open = new QPushButton(tr("Open"), clean);
    connect(open, &QPushButton::clicked, this, [this] { openSegment(m_morphRadius->value()); });
    auto* close = new QPushButton(tr("Close"), clean);
    connect(close, &QPushButton::clicked, this, [this] { closeSegment(m_morphRadius->value()); });
    auto* fill = new QPushButton(tr("Fill between slices"), clean);
    fill->setToolTip(tr("Interpolates the slices between drawn ones by shape"));
    connect(fill, &QPushButton::clicked, this, [this] { fillBetween(); });
    auto* morphRow = new QHBoxLayout();
    morphRow->addWidget(open);
    morphRow->addWidget(close);
    morphRow->addWidget(m_morphRadius);
    cleanForm->addRow(morphRow);
    cleanForm->addRow(fill);
    layout->addWidget(clean);

    auto* output = new QGroupBox(tr("Surfaces and export"), body);
    auto* outForm = new QFormLayout(output);
    m_smoothing = new QSpinBox(output);
    m_smoothing->setRange(0, 200);
    m_smoothing->setValue(10);
    outForm->addRow(tr("Smoothing"), m_smoothing);
    auto* surfaces = new QPushButton(tr("Make surfaces"), output);
    surfaces->setToolTip(tr("Adds a mesh per segment to the scene; neighbouring segments share their boundary exactly"));
    connect(surfaces, &QPushButton::clicked, this, [this] { makeSurfaces(m_smoothing->value()); });
    outForm->addRow(surfaces);
    auto* exportRow = new QHBoxLayout();
    auto* exportLabels = new QPushButton(tr("Export label map…"), output);
    exportLabels->setToolTip(tr("NIfTI, NRRD or MetaImage, or a DICOM SEG of the series (.dcm)"));
    connect(exportLabels, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export label map"), QString(),
                                                          tr("DICOM SEG (*.dcm);;NIfTI (*.nii.gz *.nii);;NRRD (*.nrrd);;MetaImage (*.mha)"));
        if (!path.isEmpty()) (void)exportLabelMap(path);
    });
    auto* exportMeshes = new QPushButton(tr("Export surfaces…"), output);
    connect(exportMeshes, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export segment surfaces"), QString(), tr("Meshes (*.stl *.ply *.obj)"));
        if (!path.isEmpty()) (void)exportSurfaces(path, m_smoothing->value());
    });
    exportRow->addWidget(exportLabels);
    exportRow->addWidget(exportMeshes);
    outForm->addRow(exportRow);
    m_anonymise = new QCheckBox(tr("Anonymise DICOM SEG (always when patient details are hidden)"), output);
    outForm->addRow(m_anonymise);
    m_opacity = new QDoubleSpinBox(output);
    m_opacity->setRange(0, 1);
    m_opacity->setSingleStep(0.1);
    m_opacity->setValue(0.5);
    connect(m_opacity, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double o) {
        if (m_syncing || m_document.labelMapNode() == plugin::kNoNode) return;
        (void)m_panels.push(std::make_unique<plugin::SetPropertyCommand>(m_document.labelMapNode(), "opacity", plugin::Value(o)));
    });
    outForm->addRow(tr("Fill opacity"), m_opacity);
    layout->addWidget(output);

    auto* progressRow = new QHBoxLayout();
    m_progress = new QProgressBar(body);
    m_progress->setRange(0, 1000);
    m_progress->setVisible(false);
    m_cancel = new QPushButton(tr("Cancel"), body);
    m_cancel->setVisible(false);
    connect(m_cancel, &QPushButton::clicked, this, [this] {
        m_job.cancel();
        setStatus(tr("Cancelled: nothing changed"));
        m_progress->setVisible(false);
        m_cancel->setVisible(false);
        emit idle();
    });
    progressRow->addWidget(m_progress);
    progressRow->addWidget(m_cancel);
    layout->addLayout(progressRow);
    m_statusLabel = new QLabel(body);
    m_statusLabel->setWordWrap(true);
    layout->addWidget(m_statusLabel);
    layout->addStretch(1);

    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    scroll->setWidget(body);
    setWidget(scroll);
}

void SegmentEditor::setStatus(const QString& text) {
    m_status = text;
    m_statusLabel->setText(text);
}

QString SegmentEditor::statusText() const { return m_status; }
bool SegmentEditor::busy() const { return m_job.isRunning() || m_statsJob.isRunning(); }

void SegmentEditor::syncViews(const volume::Volume* labels) {
    std::vector<LabelColour> colours;
    for (const auto& s : m_document.segments())
        if (s.visible) colours.push_back({s.label, s.colour});
    const bool shown = labels && m_document.labelMapShown();
    for (auto* v : m_views)
        if (v) v->setLabels(shown ? labels : nullptr, colours, m_document.labelOpacity());
}

void SegmentEditor::syncFromDocument() {
    m_syncing = true;
    const auto& segments = m_document.segments();
    const volume::Label current = currentLabel();
    m_table->setRowCount(static_cast<int>(segments.size()));
    for (std::size_t r = 0; r < segments.size(); ++r) {
        const auto& s = segments[r];
        const int row = static_cast<int>(r);
        auto* swatch = new QTableWidgetItem();
        swatch->setBackground(QColor::fromRgbF(s.colour[0], s.colour[1], s.colour[2]));
        swatch->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
        swatch->setToolTip(tr("Double click to change the colour"));
        m_table->setItem(row, kColour, swatch);
        auto* name = new QTableWidgetItem(QString::fromStdString(s.name));
        name->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsEditable);
        m_table->setItem(row, kName, name);
        auto* label = new QTableWidgetItem(QString::number(s.label));
        label->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
        m_table->setItem(row, kLabel, label);
        auto* shown = new QTableWidgetItem();
        shown->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable);
        shown->setCheckState(s.visible ? Qt::Checked : Qt::Unchecked);
        m_table->setItem(row, kShown, shown);
        for (int c = kVolume; c < kColumns; ++c) {
            auto* item = new QTableWidgetItem();
            item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
            item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            m_table->setItem(row, c, item);
        }
    }
    setCurrentLabel(current);
    if (currentLabel() == 0 && !segments.empty()) m_table->selectRow(0);
    m_opacity->setValue(m_document.labelOpacity());
    m_newButton->setEnabled(m_document.hasVolume() && m_document.labelMapNode() == plugin::kNoNode);
    m_syncing = false;
    if (!m_stroke) syncViews(m_document.labelMap().get());
    refreshStatistics();
}

void SegmentEditor::refreshStatistics() {
    const auto labels = m_document.labelMap();
    if (!labels || !m_document.hasVolume()) {
        m_statsJob.cancel();
        m_statistics.clear();
        return;
    }
    const auto image = m_document.volumePayload();
    if (!image) return;
    m_statsJob.start(tr("Segment statistics"), [this, labels, image](JobContext&) -> BackgroundJob::Finish {
        auto stats = volume::segmentStatistics(*image, *labels);
        return [this, stats = std::move(stats)] {
            m_statistics = stats;
            m_syncing = true;
            const auto& segments = m_document.segments();
            for (std::size_t r = 0; r < segments.size() && static_cast<int>(r) < m_table->rowCount(); ++r) {
                const volume::SegmentStatistics* found = nullptr;
                for (const auto& s : m_statistics)
                    if (s.label == segments[r].label) found = &s;
                const int row = static_cast<int>(r);
                m_table->item(row, kVolume)->setText(found ? QString::number(found->volumeMl(), 'f', 3) : QStringLiteral("0"));
                m_table->item(row, kMean)->setText(found ? number(found->mean) : QStringLiteral("–"));
                m_table->item(row, kMin)->setText(found ? number(found->min, 0) : QStringLiteral("–"));
                m_table->item(row, kMax)->setText(found ? number(found->max, 0) : QStringLiteral("–"));
            }
            m_syncing = false;
        };
    });
}

QStringList SegmentEditor::statisticsRows() const {
    QStringList rows;
    for (const auto& seg : m_document.segments()) {
        const volume::SegmentStatistics* found = nullptr;
        for (const auto& s : m_statistics)
            if (s.label == seg.label) found = &s;
        rows << QStringLiteral("%1  %2  %3 ml  mean %4  min %5  max %6")
                    .arg(seg.label)
                    .arg(QString::fromStdString(seg.name))
                    .arg(found ? found->volumeMl() : 0.0, 0, 'f', 3)
                    .arg(found ? number(found->mean) : QStringLiteral("–"))
                    .arg(found ? number(found->min, 0) : QStringLiteral("–"))
                    .arg(found ? number(found->max, 0) : QStringLiteral("–"));
    }
    return rows;
}

void SegmentEditor::setCurrentLabel(volume::Label label) {
    const auto& segments = m_document.segments();
    for (std::size_t r = 0; r < segments.size(); ++r)
        if (segments[r].label == label) m_table->selectRow(static_cast<int>(r));
}

volume::Label SegmentEditor::currentLabel() const {
    const int row = m_table->currentRow();
    const auto& segments = m_document.segments();
    if (row < 0 || static_cast<std::size_t>(row) >= segments.size()) return 0;
    return segments[static_cast<std::size_t>(row)].label;
}

void SegmentEditor::setBrushRadiusMm(double radius) { m_radius->setValue(radius); }
void SegmentEditor::setBrush3d(bool ball) { m_ball->setChecked(ball); }
void SegmentEditor::setOnlyBackground(bool on) { m_onlyBackground->setChecked(on); }
void SegmentEditor::setRange(double lower, double upper) {
    m_lower->setValue(lower);
    m_upper->setValue(upper);
}
void SegmentEditor::setGrowMethod(int method) { m_growMethod->setCurrentIndex(method); }

void SegmentEditor::useBrush(int mode) {
    m_paintButton->setChecked(mode == 0);
    m_eraseButton->setChecked(mode == 1);
    m_seedButton->setChecked(mode == 2);
    if (mode >= 0 && !ready()) {
        m_paintButton->setChecked(false);
        m_eraseButton->setChecked(false);
        m_seedButton->setChecked(false);
        mode = -1;
    }
    for (auto* v : m_views)
        if (v) v->setBrushRadiusMm(m_radius->value());
    const SliceTool tool = mode == 0 ? SliceTool::Paint : mode == 1 ? SliceTool::Erase : mode == 2 ? SliceTool::Seed : SliceTool::Navigate;
    emit toolRequested(tool);
}

void SegmentEditor::onPaintStroke(int view, const Vec3d& p, const Vec3d& normal, int phase) {
    const auto* sliceView = m_views[static_cast<std::size_t>(view)];
    const bool erase = sliceView && sliceView->tool() == SliceTool::Erase;
    const volume::Label label = currentLabel();
    if (phase == 0) {
        m_stroke.reset();
        m_strokeChanged = 0;
        if (!ready() || m_job.isRunning()) return;
        auto copy = volume::editable(*m_document.labelMap());
        if (!copy) {
            setStatus(QString::fromStdString(copy.errorText()));
            return;
        }
        m_stroke = std::make_shared<volume::Volume>(std::move(*copy));
    }
    if (!m_stroke) return;
    volume::Brush brush{p, m_radius->value(), std::nullopt};
    if (!m_ball->isChecked()) brush.planeNormal = normal;
    const auto overwrite = m_onlyBackground->isChecked() ? volume::Overwrite::Background : volume::Overwrite::All;
    m_strokeChanged += erase ? volume::paint(*m_stroke, brush, 0, overwrite, label) : volume::paint(*m_stroke, brush, label, overwrite);
    if (phase < 2) {
        syncViews(m_stroke.get());
        return;
    }
    std::shared_ptr<const volume::Volume> done = std::move(m_stroke);
    m_stroke.reset();
    if (m_strokeChanged == 0) {
        syncViews(m_document.labelMap().get());
        return;
    }
    const QString text = erase ? tr("Erase segment %1").arg(label) : tr("Paint segment %1").arg(label);
    if (auto ok = m_panels.push(std::make_unique<SetLabelsCommand>(m_document.labelMapNode(), done, text.toStdString())); !ok)
        setStatus(QString::fromStdString(ok.errorText()));
    else
        setStatus(tr("%1: %2 voxels").arg(text).arg(m_strokeChanged));
}

void SegmentEditor::onSeedPicked(const Vec3d& p) { growFrom(p); }

}  // namespace isolab::app
