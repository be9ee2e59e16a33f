#include "SubdivisionEditor.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "EditorDockBody.h"
#include "PluginPanels.h"
#include "core/SplineEditing.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/Subdivision.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "views/SurfaceView.h"

namespace isolab::app {

using plugin::NodeId;
using plugin::Value;

namespace {

std::vector<double> listOf(const plugin::ParameterValues& values, const char* name) {
    const Value* v = values.find(name);
    return v && std::holds_alternative<std::vector<double>>(*v) ? std::get<std::vector<double>>(*v) : std::vector<double>{};
}

QString number(double v) { return QString::number(v, 'g', 6); }

}  // namespace

SubdivisionEditor::SubdivisionEditor(PluginPanels& panels, SurfaceView* view, QWidget* parent)
    : QDockWidget(tr("Subdivision"), parent), m_panels(panels), m_view(view) {
    setObjectName("subdivisionEditorDock");
    const EditorDockBody body = makeEditorDockBody(this,
                                                   tr("Select a mesh made by the Subdivision surface panel in the Scene dock: its control cage is "
                                                      "drawn over it, and clicking a cage edge or vertex there creases it or makes it a corner."),
                                                   "subdivision");
    m_hint = body.hint;
    m_form = body.form;
    m_summary = body.summary;
    m_status = body.status;
    QFormLayout* form = body.formLayout;
    m_sharpness = new QDoubleSpinBox(m_form);
    m_sharpness->setObjectName("subdivisionSharpness");
    m_sharpness->setRange(0.1, 10);
    m_sharpness->setSingleStep(0.5);
    m_sharpness->setValue(10);
    m_sharpness->setToolTip(tr("Sharpness of new creases and corners: 10 is sharp at every level, s < 10 sharp for s levels, then smooth"));
    m_list = new QListWidget(m_form);
    m_list->setObjectName("subdivisionFeatures");
    m_list->setToolTip(tr("The node's creases (cage edges) and corners (cage vertices)"));
    m_remove = new QPushButton(tr("Remove"), m_form);
    m_remove->setObjectName("subdivisionRemove");
    m_remove->setToolTip(tr("Remove the selected crease or corner (one undo step)"));
    auto* hint = new QLabel(tr("Click a cage edge in the 3-D view to crease it, a cage vertex to make it a corner; click again to remove."), m_form);
    hint->setWordWrap(true);
    form->addRow(tr("Sharpness"), m_sharpness);
    form->addRow(hint);
    form->addRow(m_list);
    form->addRow(QString(), m_remove);
    form->addRow(m_status);

    connect(m_remove, &QPushButton::clicked, this, [this] {
        const int row = m_list->currentRow();
        if (row < 0) return;
        auto creases = this->creases(), corners = this->corners();
        const std::size_t nCreases = creases.size() / 3;
        if (static_cast<std::size_t>(row) < nCreases) creases.erase(creases.begin() + 3 * row, creases.begin() + 3 * row + 3);
        else {
            const std::size_t k = static_cast<std::size_t>(row) - nCreases;
            corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(2 * k), corners.begin() + static_cast<std::ptrdiff_t>(2 * k + 2));
        }
        const Status ok = commit(creases, corners);
        m_status->setText(ok ? QString() : QString::fromStdString(ok.errorText()));
    });
    connect(&m_panels, &PluginPanels::sceneChanged, this, [this] {
        if (m_node == plugin::kNoNode) return;
        if (!m_panels.scene()->find(m_node)) setNode(plugin::kNoNode);
        else reload();
    });
    if (m_view) {
        connect(m_view, &SurfaceView::overlayLinePressed, this, [this](int index) {
            if (m_node == plugin::kNoNode || index < 0 || index >= static_cast<int>(m_edges.size())) return;
            const auto& e = m_edges[static_cast<std::size_t>(index)];
            const Status ok = toggleCrease(e[0], e[1]);
            m_status->setText(ok ? QString() : QString::fromStdString(ok.errorText()));
        });
        connect(m_view, &SurfaceView::controlPointPressed, this, [this](int index) {
            if (m_node == plugin::kNoNode || index < 0 || index >= static_cast<int>(m_cage.vertexCount())) return;
            const Status ok = toggleCorner(static_cast<std::uint32_t>(index));
            m_status->setText(ok ? QString() : QString::fromStdString(ok.errorText()));
        });
    }
}

SubdivisionEditor::~SubdivisionEditor() = default;

void SubdivisionEditor::setNode(NodeId id) {
    if (id != plugin::kNoNode && m_panels.editorOf(id) != kAlgorithm) id = plugin::kNoNode;
    const bool had = m_node != plugin::kNoNode;
    m_node = id;
    m_status->clear();
    if (m_node == plugin::kNoNode) {
        m_hint->show();
        m_form->hide();
        m_cage = {};
        m_edges.clear();
        if (had && m_view) m_view->setEditOverlay({});
        return;
    }
    reload();
}

void SubdivisionEditor::reload() {
    // What the node records (after an undo too); the panel shows the same while it edits it.
    auto recorded = m_panels.recordedValues(m_node);
    if (!recorded) {
        m_status->setText(QString::fromStdString(recorded.errorText()));
        return;
    }
    m_values = std::move(*recorded);
    m_hint->hide();
    m_form->show();
    // The cage as the algorithm reads it: the node's mesh in scene coordinates or the input file.
    Result<geom::PolygonMesh> cage = Result<geom::PolygonMesh>::failure("the node records no cage (node or input)");
    QString source;
    if (const Value* ref = m_values.find("node"); ref && std::holds_alternative<plugin::NodeRef>(*ref)) {
        const NodeId cageId = std::get<plugin::NodeRef>(*ref).id;
        auto world = plugin::worldMesh(*m_panels.scene(), cageId);
        if (world) cage = geom::polygonMeshFromTriangles(*world);
        else cage = Result<geom::PolygonMesh>::failureFrom(world);
        if (const plugin::Node* n = m_panels.scene()->find(cageId)) source = QString::fromStdString(n->name);
    } else if (const Value* path = m_values.find("input"); path && std::holds_alternative<std::string>(*path) &&
                                                              !std::get<std::string>(*path).empty()) {
        cage = geom::readPolygonMesh(std::get<std::string>(*path));
        source = QString::fromStdString(std::get<std::string>(*path));
    }
    const Value* schemeValue = m_values.find("scheme");
    auto scheme = geom::schemeFromName(schemeValue && std::holds_alternative<std::string>(*schemeValue) ? std::get<std::string>(*schemeValue)
                                                                                                        : std::string("catmull-clark"));
    const Value* join = m_values.find("join-triangles");
    if (!cage || !scheme) {
        m_cage = {};
        m_edges.clear();
        m_status->setText(QString::fromStdString(!cage ? cage.errorText() : scheme.errorText()));
        if (m_view) m_view->setEditOverlay({});
        return;
    }
    m_cage = geom::subdivisionCage(std::move(*cage), *scheme, !join || !std::holds_alternative<bool>(*join) || std::get<bool>(*join));
    m_edges.clear();
    for (std::size_t f = 0; f < m_cage.faceCount(); ++f) {
        const auto face = m_cage.face(f);
        for (std::size_t i = 0; i < face.size(); ++i) {
            const std::uint32_t a = face[i], b = face[(i + 1) % face.size()];
            m_edges.push_back({std::min(a, b), std::max(a, b)});
        }
    }
    std::sort(m_edges.begin(), m_edges.end());
    m_edges.erase(std::unique(m_edges.begin(), m_edges.end()), m_edges.end());

    const auto creases = this->creases(), corners = this->corners();
    m_list->clear();
    for (std::size_t i = 0; i + 2 < creases.size(); i += 3)
        m_list->addItem(tr("crease %1-%2: sharpness %3").arg(creases[i]).arg(creases[i + 1]).arg(number(creases[i + 2])));
    for (std::size_t i = 0; i + 1 < corners.size(); i += 2) m_list->addItem(tr("corner %1: sharpness %2").arg(corners[i]).arg(number(corners[i + 1])));
    m_summary->setText(tr("%1 cage of '%2': %3 vertices, %4 faces, %5 edges; %6 creases, %7 corners")
                           .arg(QString::fromStdString(geom::schemeName(*scheme)), source)
                           .arg(m_cage.vertexCount())
                           .arg(m_cage.faceCount())
                           .arg(m_edges.size())
                           .arg(creases.size() / 3)
                           .arg(corners.size() / 2));
    if (!m_view) return;
    splines::EditOverlay overlay;
    overlay.dragPoints = false;
    overlay.pickLines = true;
    overlay.controlPoints = m_cage.points;
    for (const auto& e : m_edges) overlay.polygon.push_back({m_cage.points[e[0]], m_cage.points[e[1]]});
    for (std::size_t i = 0; i + 2 < creases.size(); i += 3) {
        const auto a = static_cast<std::size_t>(creases[i]), b = static_cast<std::size_t>(creases[i + 1]);
        if (a < m_cage.vertexCount() && b < m_cage.vertexCount()) overlay.highlighted.push_back({m_cage.points[a], m_cage.points[b]});
    }
    for (std::size_t i = 0; i + 1 < corners.size(); i += 2) {
        const auto v = static_cast<std::size_t>(corners[i]);
        if (v < m_cage.vertexCount()) overlay.joinPoints.push_back(m_cage.points[v]);
    }
    m_view->setEditOverlay(overlay);
}

std::vector<double> SubdivisionEditor::creases() const { return listOf(m_values, "creases"); }
std::vector<double> SubdivisionEditor::corners() const { return listOf(m_values, "corners"); }

void SubdivisionEditor::setSharpness(double sharpness) { m_sharpness->setValue(sharpness); }
double SubdivisionEditor::sharpness() const { return m_sharpness->value(); }
QString SubdivisionEditor::statusText() const { return m_status->text(); }

Status SubdivisionEditor::toggleCrease(std::uint32_t a, std::uint32_t b) {
    auto creases = this->creases();
    bool removed = false;
    for (std::size_t i = 0; i + 2 < creases.size(); i += 3) {
        const auto x = static_cast<std::uint32_t>(creases[i]), y = static_cast<std::uint32_t>(creases[i + 1]);
        if ((x == a && y == b) || (x == b && y == a)) {
            creases.erase(creases.begin() + static_cast<std::ptrdiff_t>(i), creases.begin() + static_cast<std::ptrdiff_t>(i + 3));
            removed = true;
            break;
        }
    }
    if (!removed) creases.insert(creases.end(), {double(a), double(b), sharpness()});
    return commit(creases, corners());
}

Status SubdivisionEditor::toggleCorner(std::uint32_t v) {
    auto corners = this->corners();
    bool removed = false;
    for (std::size_t i = 0; i + 1 < corners.size(); i += 2)
        if (static_cast<std::uint32_t>(corners[i]) == v) {
            corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(i), corners.begin() + static_cast<std::ptrdiff_t>(i + 2));
            removed = true;
            break;
        }
    if (!removed) corners.insert(corners.end(), {double(v), sharpness()});
    return commit(creases(), corners);
}

Status SubdivisionEditor::commit(const std::vector<double>& creases, const std::vector<double>& corners) {
    if (m_node == plugin::kNoNode) return Status::failure("no subdivision node is being edited");
    // Through the panel, loaded with the node's recorded values (editNode): the one re-run path.
    if (auto ok = m_panels.editNode(m_node); !ok) return ok;
    plugin::ParameterForm* form = m_panels.formFor(kAlgorithm);
    if (!form) return Status::failure("no Subdivision surface panel");
    plugin::ParameterValues values = form->values();
    // An empty list clears the field (an optional list left empty is not given).
    values.set("creases", creases);
    values.set("corners", corners);
    const plugin::ParameterValues before = form->values();
    form->setValues(values);
    auto applied = m_panels.apply(kAlgorithm);
    if (!applied) {
        form->setValues(before);  // the node is unchanged: so is the panel
        return applied;
    }
    return Ok{};
}

}  // namespace isolab::app
