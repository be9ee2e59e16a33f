#include "SplineEditor.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>
#include <sstream>

#include "EditorDockBody.h"
#include "PluginPanels.h"
#include "isolab/plugin/SceneDisplay.h"
#include "isolab/plugin/SceneQuery.h"
#include "views/SurfaceView.h"

namespace isolab::app {

using plugin::NodeId;
using plugin::Value;
using splines::JoinRule;

namespace {

QString knotText(const std::vector<double>& knots) {
    QStringList parts;
    for (double k : knots) parts << QString::number(k, 'g', 12);
    return parts.join(", ");
}

/// "0, 0, 1.5, 2" (commas or spaces) as numbers; nullopt naming the bad entry.
Result<std::vector<double>> parseKnots(const QString& text) {
    std::vector<double> out;
    const QStringList parts = text.split(QRegExp("[,;\\s]+"), Qt::SkipEmptyParts);
    for (const QString& part : parts) {
        bool ok = false;
        const double v = part.toDouble(&ok);
        if (!ok || !std::isfinite(v)) return Result<std::vector<double>>::failure(QStringLiteral("knots: '%1' is not a number").arg(part).toStdString());
        out.push_back(v);
    }
    return out;
}

/// The node's own knot property, or the knots its kind implies when it has none.
std::vector<double> shownKnots(const plugin::Node& node, const char* key, const std::vector<double>& implied) {
    const Value* v = node.property(key);
    if (v && std::holds_alternative<std::vector<double>>(*v) && !std::get<std::vector<double>>(*v).empty())
        return std::get<std::vector<double>>(*v);
    return implied;
}

}  // namespace

SplineEditor::SplineEditor(PluginPanels& panels, SurfaceView* view, QWidget* parent)
    : QDockWidget(tr("Spline"), parent), m_panels(panels), m_view(view) {
    setObjectName("splineEditorDock");
    const EditorDockBody body = makeEditorDockBody(this,
                                                   tr("Select a curve or surface in the Scene dock to edit it: drag its control points in the "
                                                      "3-D view, or edit them, the weights, degree and knots here. Make one with Plugins > Splines."),
                                                   "spline");
    m_hint = body.hint;
    m_form = body.form;
    m_summary = body.summary;
    m_status = body.status;
    QFormLayout* form = body.formLayout;

    m_showPolygon = new QCheckBox(tr("Control net"), m_form);
    m_showPolygon->setObjectName("splineShowNet");
    m_showPolygon->setChecked(true);
    m_showKnots = new QCheckBox(tr("Knot points"), m_form);
    m_showKnots->setObjectName("splineShowKnots");
    m_showKnots->setChecked(true);
    m_showComb = new QCheckBox(tr("Curvature comb"), m_form);
    m_showComb->setObjectName("splineShowComb");
    m_showComb->setToolTip(tr("Teeth of length proportional to the curvature, pointing away from the centre of curvature"));
    m_combScale = new QDoubleSpinBox(m_form);
    m_combScale->setObjectName("splineCombScale");
    m_combScale->setRange(0.01, 5);
    m_combScale->setSingleStep(0.05);
    m_combScale->setValue(0.25);
    m_combScale->setToolTip(tr("The longest tooth as a fraction of the control net's size"));
    auto* shows = new QHBoxLayout;
    shows->addWidget(m_showPolygon);
    shows->addWidget(m_showKnots);
    shows->addWidget(m_showComb);
    shows->addWidget(m_combScale);
    shows->addStretch(1);

    m_joinRule = new QComboBox(m_form);
    m_joinRule->setObjectName("splineJoinRule");
    m_joinRule->addItem(tr("C0 (free handles)"), static_cast<int>(JoinRule::Free));
    m_joinRule->addItem(tr("G1 (tangent direction kept)"), static_cast<int>(JoinRule::G1));
    m_joinRule->addItem(tr("C1 (derivative kept)"), static_cast<int>(JoinRule::C1));
    m_joinRule->setCurrentIndex(2);
    m_joinRule->setToolTip(tr("What moving a handle beside a join (a knot of multiplicity equal to the degree) does to the "
                              "handle on the other side; moving the join point carries both handles"));
    m_enforce = new QPushButton(tr("Make joins"), m_form);
    m_enforce->setObjectName("splineEnforceJoins");
    m_enforce->setToolTip(tr("Move the handle after every join so that all joins have the chosen continuity (one undo step)"));
    auto* joins = new QHBoxLayout;
    joins->addWidget(m_joinRule, 1);
    joins->addWidget(m_enforce);

    m_table = new QTableWidget(m_form);
    m_table->setObjectName("splinePoints");
    m_table->setColumnCount(4);
    m_table->setHorizontalHeaderLabels({tr("x (mm)"), tr("y (mm)"), tr("z (mm)"), tr("weight")});
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->setMinimumHeight(160);
    m_table->setToolTip(tr("Control points in the node's coordinates; weights of NURBS (convert other kinds with 'To NURBS')"));

    m_degreeU = new QSpinBox(m_form);
    m_degreeU->setObjectName("splineDegreeU");
    m_degreeU->setRange(1, 32);
    m_degreeV = new QSpinBox(m_form);
    m_degreeV->setObjectName("splineDegreeV");
    m_degreeV->setRange(1, 32);
    m_knotsU = new QLineEdit(m_form);
    m_knotsU->setObjectName("splineKnotsU");
    m_knotsU->setToolTip(tr("The knot vector, non-decreasing, points + degree + 1 values (Enter applies)"));
    m_knotsV = new QLineEdit(m_form);
    m_knotsV->setObjectName("splineKnotsV");
    m_knotsV->setToolTip(m_knotsU->toolTip());

    m_knotValue = new QDoubleSpinBox(m_form);
    m_knotValue->setObjectName("splineKnotValue");
    m_knotValue->setDecimals(6);
    m_knotValue->setRange(-1e9, 1e9);
    m_direction = new QComboBox(m_form);
    m_direction->setObjectName("splineDirection");
    m_direction->addItems({"u", "v"});
    m_insertKnot = new QPushButton(tr("Insert knot"), m_form);
    m_insertKnot->setObjectName("splineInsertKnot");
    m_insertKnot->setToolTip(tr("Insert the knot once (Boehm): the shape stays, one more control point"));
    m_elevate = new QPushButton(tr("Elevate degree"), m_form);
    m_elevate->setObjectName("splineElevate");
    m_elevate->setToolTip(tr("Raise the degree by one: the shape stays"));
    auto* toNurbs = new QPushButton(tr("To NURBS"), m_form);
    toNurbs->setObjectName("splineToNurbs");
    toNurbs->setToolTip(tr("Store the node as a NURBS (knots and weights in full) so that its weights can be edited"));
    auto* ops = new QHBoxLayout;
    ops->addWidget(m_knotValue, 1);
    ops->addWidget(m_direction);
    ops->addWidget(m_insertKnot);
    auto* ops2 = new QHBoxLayout;
    ops2->addWidget(m_elevate);
    ops2->addWidget(toNurbs);
    ops2->addStretch(1);

    form->addRow(tr("Show"), shows);
    form->addRow(tr("Joins"), joins);
    form->addRow(m_table);
    form->addRow(tr("Degree (u)"), m_degreeU);
    form->addRow(tr("Knots (u)"), m_knotsU);
    form->addRow(tr("Degree (v)"), m_degreeV);
    form->addRow(tr("Knots (v)"), m_knotsV);
    form->addRow(tr("Knot"), ops);
    form->addRow(ops2);
    form->addRow(m_status);

    for (QCheckBox* box : {m_showPolygon, m_showKnots, m_showComb}) connect(box, &QCheckBox::toggled, this, [this] { updateOverlay(); });
    connect(m_combScale, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { updateOverlay(); });
    connect(m_enforce, &QPushButton::clicked, this, [this] { report(enforceJoins()); });
    connect(m_table, &QTableWidget::cellChanged, this, &SplineEditor::onCellChanged);
    connect(m_table, &QTableWidget::currentCellChanged, this, [this](int row) {
        if (m_loading) return;
        m_selected = row;
        updateOverlay();
    });
    connect(m_degreeU, qOverload<int>(&QSpinBox::valueChanged), this, [this](int d) {
        if (!m_loading) report(setDegree(false, d));
    });
    connect(m_degreeV, qOverload<int>(&QSpinBox::valueChanged), this, [this](int d) {
        if (!m_loading) report(setDegree(true, d));
    });
    for (QLineEdit* edit : {m_knotsU, m_knotsV})
        connect(edit, &QLineEdit::editingFinished, this, [this, edit] {
            if (m_loading || !edit->isModified()) return;
            edit->setModified(false);
            auto knots = parseKnots(edit->text());
            if (!knots) {
                report(Status::failureFrom(knots));
                return;
            }
            report(setKnots(edit == m_knotsV, *knots));
        });
    connect(m_insertKnot, &QPushButton::clicked, this, [this] { report(insertKnot(m_direction->currentIndex() == 1, m_knotValue->value())); });
    connect(m_elevate, &QPushButton::clicked, this, [this] { report(elevateDegree(m_direction->currentIndex() == 1)); });
    connect(toNurbs, &QPushButton::clicked, this, [this] {
        if (m_net) report(push(splines::rationalProperties(*m_net), "Convert to NURBS"));
    });
    connect(&m_panels, &PluginPanels::sceneChanged, this, [this] {
        if (m_node == plugin::kNoNode) return;
        if (!m_panels.scene()->find(m_node)) setNode(plugin::kNoNode);
        else reload();
    });
    if (m_view) {
        // The overlay is shared with the other editors (Subdivision, Pose): only this dock's own net is its to select.
        connect(m_view, &SurfaceView::controlPointPressed, this, [this](int index) {
            if (m_net) selectPoint(index);
        });
        connect(m_view, &SurfaceView::controlPointDragged, this, [this](int index, double x, double y, double z) { onDragged(index, {x, y, z}); });
        connect(m_view, &SurfaceView::controlPointReleased, this, [this](int index, double x, double y, double z) { onReleased(index, {x, y, z}); });
    }
}

SplineEditor::~SplineEditor() = default;

void SplineEditor::setNode(NodeId id) {
    const plugin::Node* node = id == plugin::kNoNode ? nullptr : m_panels.scene()->find(id);
    if (!node || (node->type != "curve" && node->type != "surface")) id = plugin::kNoNode;
    if (id != m_node) m_selected = -1;
    m_node = id;
    m_status->clear();
    reload();
}

void SplineEditor::reload() {
    m_net.reset();
    if (m_node != plugin::kNoNode) {
        auto net = splines::controlNet(*m_panels.scene(), m_node);
        if (net) m_net = std::move(*net);
        else m_status->setText(QString::fromStdString(net.errorText()));
    }
    m_hint->setVisible(!m_net);
    m_form->setVisible(m_net.has_value());
    if (!m_net) {
        if (m_view) m_view->setEditOverlay({});
        return;
    }
    const auto& net = *m_net;
    const plugin::Node& node = *m_panels.scene()->find(m_node);
    if (m_selected >= static_cast<int>(net.points.size())) m_selected = -1;
    m_loading = true;
    const bool curve = net.isCurve();
    const auto continuity = splines::joinContinuity(net);
    int c1 = 0, g1 = 0, c0 = 0;
    for (JoinRule r : continuity) (r == JoinRule::C1 ? c1 : r == JoinRule::G1 ? g1 : c0)++;
    QString summary = curve ? tr("%1 curve '%2': degree %3, %4 control points%5")
                                  .arg(QString::fromStdString(net.kind), QString::fromStdString(node.name))
                                  .arg(net.curve.curve.degree)
                                  .arg(net.points.size())
                                  .arg(net.closed ? tr(", closed") : QString())
                            : tr("%1 surface '%2': degree %3 x %4, %5 x %6 control points")
                                  .arg(QString::fromStdString(net.kind), QString::fromStdString(node.name))
                                  .arg(net.surface.surface.degreeU)
                                  .arg(net.surface.surface.degreeV)
                                  .arg(net.countU)
                                  .arg(net.countV);
    summary += continuity.empty() ? tr("; no joins")
                                  : (continuity.size() == 1 ? tr("; 1 join: ") : tr("; %1 joins: ").arg(continuity.size())) +
                                        tr("%1 C1, %2 G1, %3 C0 only").arg(c1).arg(g1).arg(c0);
    m_summary->setText(summary);
    m_degreeU->setValue(curve ? net.curve.curve.degree : net.surface.surface.degreeU);
    m_degreeV->setValue(curve ? 1 : net.surface.surface.degreeV);
    m_degreeV->setEnabled(!curve);
    m_degreeU->setEnabled(net.kind != "polyline");
    // Bezier knots follow from the segments; a closed B-spline's are the periodic ones.
    const bool ownKnots = net.kind == "bspline" || net.kind == "nurbs";
    if (curve) {
        m_knotsU->setText(net.closed ? knotText(shownKnots(node, "knots", {})) : knotText(shownKnots(node, "knots", net.curve.curve.knots)));
        m_knotsV->clear();
    } else {
        m_knotsU->setText(knotText(shownKnots(node, "knots_u", net.surface.surface.knotsU)));
        m_knotsV->setText(knotText(shownKnots(node, "knots_v", net.surface.surface.knotsV)));
    }
    m_knotsU->setPlaceholderText(net.closed ? tr("uniform (periodic)") : tr("uniform clamped"));
    m_knotsU->setEnabled(ownKnots);
    m_knotsV->setEnabled(ownKnots && !curve);
    m_direction->setEnabled(!curve);
    if (!curve) {
        // Knot insertion needs a value inside the domain; keep the user's when it still is.
        const auto& s = net.surface.surface;
        const bool v = m_direction->currentIndex() == 1;
        const auto& k = v ? s.knotsV : s.knotsU;
        const int p = v ? s.degreeV : s.degreeU;
        m_knotValue->setToolTip(tr("Inside [%1, %2]").arg(k[static_cast<std::size_t>(p)]).arg(k[k.size() - static_cast<std::size_t>(p) - 1]));
    } else {
        m_knotValue->setToolTip(tr("Inside [%1, %2]").arg(net.curve.curve.uMin()).arg(net.curve.curve.uMax()));
    }
    m_enforce->setEnabled(!net.joins.empty());
    m_showComb->setEnabled(curve);
    m_loading = false;
    fillTable();
    updateOverlay();
}

void SplineEditor::fillTable() {
    if (!m_net) return;
    const auto& net = *m_net;
    m_loading = true;
    const QSignalBlocker block(m_table);
    m_table->setRowCount(static_cast<int>(net.points.size()));
    QStringList labels;
    for (std::size_t i = 0; i < net.points.size(); ++i) {
        labels << (net.isCurve() ? QString::number(i) : QStringLiteral("%1, %2").arg(i / static_cast<std::size_t>(net.countV)).arg(i % static_cast<std::size_t>(net.countV)));
        const double values[4] = {net.points[i].x, net.points[i].y, net.points[i].z, net.weights[i]};
        for (int c = 0; c < 4; ++c) {
            auto* item = new QTableWidgetItem(QString::number(values[c], 'g', 10));
            if (c == 3 && !net.rational()) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
            m_table->setItem(static_cast<int>(i), c, item);
        }
    }
    m_table->setVerticalHeaderLabels(labels);
    if (m_selected >= 0) m_table->setCurrentCell(m_selected, 0);
    m_loading = false;
}

void SplineEditor::updateOverlay() {
    if (!m_view) return;
    if (!m_net) {
        m_view->setEditOverlay({});
        return;
    }
    m_view->setEditOverlay(splines::editOverlay(*m_net, overlayOptions(), m_selected));
}

void SplineEditor::selectPoint(int index) {
    m_selected = index;
    if (m_net && index >= 0 && index < static_cast<int>(m_net->points.size())) {
        m_loading = true;
        m_table->setCurrentCell(index, 0);
        m_loading = false;
    }
    updateOverlay();
}

void SplineEditor::setJoinRule(JoinRule rule) { m_joinRule->setCurrentIndex(m_joinRule->findData(static_cast<int>(rule))); }
JoinRule SplineEditor::joinRule() const { return static_cast<JoinRule>(m_joinRule->currentData().toInt()); }

void SplineEditor::setOverlayOptions(const splines::OverlayOptions& options) {
    const QSignalBlocker a(m_showPolygon), b(m_showKnots), c(m_showComb), d(m_combScale);
    m_showPolygon->setChecked(options.polygon);
    m_showKnots->setChecked(options.knots);
    m_showComb->setChecked(options.comb);
    m_combScale->setValue(options.combScale);
    updateOverlay();
}

splines::OverlayOptions SplineEditor::overlayOptions() const {
    splines::OverlayOptions o;
    o.polygon = m_showPolygon->isChecked();
    o.knots = m_showKnots->isChecked();
    o.comb = m_showComb->isChecked() && m_net && m_net->isCurve();
    o.combScale = m_combScale->value();
    return o;
}

QString SplineEditor::statusText() const { return m_status->text(); }

void SplineEditor::report(const Status& status) {
    if (!status) reload();  // the widgets show the node as it is
    m_status->setText(status ? QString() : QString::fromStdString(status.errorText()));
}

Status SplineEditor::push(const std::map<std::string, Value>& changes, const std::string& text) {
    if (m_node == plugin::kNoNode) return Status::failure("no curve or surface is being edited");
    const plugin::Node* node = m_panels.scene()->find(m_node);
    bool same = node != nullptr;
    for (const auto& [key, value] : changes) same = same && node->property(key) && *node->property(key) == value;
    if (same) return Ok{};  // nothing to undo
    auto command = splines::editCommand(*m_panels.scene(), m_node, changes, text);
    if (!command) return Status::failureFrom(command);
    auto pushed = m_panels.push(std::move(*command));
    if (pushed) m_status->clear();
    return pushed;
}

Status SplineEditor::movePoint(int index, const geom::Point3& local) {
    if (!m_net || index < 0 || index >= static_cast<int>(m_net->points.size())) return Status::failure("no such control point");
    const auto points = splines::movedPoints(*m_net, static_cast<std::size_t>(index), local, joinRule());
    return push({{"points", splines::pointsValue(points)}}, "Move control point " + std::to_string(index));
}

Status SplineEditor::setWeight(int index, double weight) {
    if (!m_net || index < 0 || index >= static_cast<int>(m_net->points.size())) return Status::failure("no such control point");
    if (!m_net->rational()) return Status::failure("weights: only a NURBS has weights (convert it with 'To NURBS' first)");
    std::vector<double> weights = m_net->weights;
    weights[static_cast<std::size_t>(index)] = weight;
    return push({{"weights", weights}}, "Change weight " + std::to_string(index));
}

Status SplineEditor::setKnots(bool alongV, const std::vector<double>& knots) {
    if (!m_net) return Status::failure("no curve or surface is being edited");
    const char* key = m_net->isCurve() ? "knots" : (alongV ? "knots_v" : "knots_u");
    return push({{key, knots}}, "Change " + std::string(key));
}

Status SplineEditor::setDegree(bool alongV, int degree) {
    if (!m_net) return Status::failure("no curve or surface is being edited");
    const char* key = m_net->isCurve() ? "degree" : (alongV ? "degree_v" : "degree_u");
    return push({{key, static_cast<std::int64_t>(degree)}}, "Change " + std::string(key));
}

Status SplineEditor::enforceJoins() {
    if (!m_net) return Status::failure("no curve or surface is being edited");
    if (joinRule() == JoinRule::Free) return Ok{};
    return push({{"points", splines::pointsValue(splines::enforcedJoins(*m_net, joinRule()))}},
                "Make joins " + std::string(splines::joinRuleName(joinRule())));
}

Status SplineEditor::insertKnot(bool alongV, double u) {
    if (!m_net) return Status::failure("no curve or surface is being edited");
    auto properties = splines::insertedKnotProperties(*m_net, alongV, u);
    if (!properties) return Status::failureFrom(properties);
    std::ostringstream text;
    text << "Insert knot " << u;
    return push(*properties, text.str());
}

Status SplineEditor::elevateDegree(bool alongV) {
    if (!m_net) return Status::failure("no curve or surface is being edited");
    auto properties = splines::elevatedDegreeProperties(*m_net, alongV);
    if (!properties) return Status::failureFrom(properties);
    return push(*properties, "Elevate degree");
}

void SplineEditor::onCellChanged(int row, int column) {
    if (m_loading || !m_net || row < 0 || row >= static_cast<int>(m_net->points.size())) return;
    bool ok = false;
    const double value = m_table->item(row, column)->text().toDouble(&ok);
    if (!ok || !std::isfinite(value)) {
        report(Status::failure(tr("'%1' is not a number").arg(m_table->item(row, column)->text()).toStdString()));
        return;
    }
    if (column == 3) {
        report(setWeight(row, value));
        return;
    }
    geom::Point3 p = m_net->points[static_cast<std::size_t>(row)];
    p[column] = value;
    report(movePoint(row, p));
}

void SplineEditor::onDragged(int index, const geom::Point3& world) {
    if (!m_net || index < 0 || index >= static_cast<int>(m_net->points.size())) return;
    m_dragged = true;
    const geom::Point3 local = m_net->worldFromNode.inverse()(world);
    const auto points = splines::movedPoints(*m_net, static_cast<std::size_t>(index), local, joinRule());
    auto node = splines::editedNode(*m_panels.scene(), m_node, {{"points", splines::pointsValue(points)}});
    if (!node) {
        m_status->setText(QString::fromStdString(node.errorText()));
        return;
    }
    // The preview: the moved net over the surface as the node would make it.
    if (auto moved = splines::controlNet(*node, m_net->worldFromNode); moved && m_view)
        m_view->setEditOverlay(splines::editOverlay(*moved, overlayOptions(), index));
    if (auto mesh = plugin::displayMesh(*node))
        m_panels.setLivePreview(m_node, std::make_shared<const geom::TriangleMesh>(std::move(*mesh)));
}

void SplineEditor::onReleased(int index, const geom::Point3& world) {
    if (!m_net || !m_dragged) return;  // a click selects
    m_dragged = false;
    const NodeId id = m_node;
    const geom::Point3 local = m_net->worldFromNode.inverse()(world);
    const Status moved = movePoint(index, local);
    m_panels.setLivePreview(id, nullptr);
    report(moved);
}

}  // namespace isolab::app
