#include "CsgEditor.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEventLoop>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPointer>
#include <QPushButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <set>

#include "PluginPanels.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/geom/SelfIntersection.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::app {

using namespace plugin;

namespace csg {

namespace {

std::vector<double> toValue(const geom::Matrix4& m) { return std::vector<double>(m.a.begin(), m.a.end()); }

std::string describe(const Node& node) { return describeNode(node); }

std::string textOf(const Node& node, const char* key, const std::string& fallback) {
    const Value* v = node.property(key);
    return v && std::holds_alternative<std::string>(*v) ? std::get<std::string>(*v) : fallback;
}

double realOf(const Node& node, const char* key, double fallback) {
    const Value* v = node.property(key);
    return v && std::holds_alternative<double>(*v) ? std::get<double>(*v) : fallback;
}

/// The operands @p ids (children of a csg node) placed by their own transforms.
Result<std::vector<Operand>> operandsFrom(const Scene& scene, const std::vector<NodeId>& ids) {
    std::vector<Operand> out;
    for (NodeId id : ids) {
        const Node* n = scene.find(id);
        if (!n) return Result<std::vector<Operand>>::failure("no node " + std::to_string(id));
        if (!n->mesh || n->mesh->triangleCount() == 0)
            return Result<std::vector<Operand>>::failure(describe(*n) + " has no mesh, so it cannot be a CSG operand (a primitive, mesh or csg node is needed)");
        auto local = localTransform(*n);
        if (!local) return Result<std::vector<Operand>>::failureFrom(local);
        out.push_back({describe(*n), n->mesh, local->matrix().a});
    }
    return out;
}

/// The children of @p id that are operands (SceneQuery's rule), in order.
std::vector<NodeId> operandIds(const Scene& scene, NodeId id) {
    std::vector<NodeId> ids;
    for (NodeId c : scene.node(id).children)
        if (isCsgOperand(scene.node(c))) ids.push_back(c);
    return ids;
}

/// Applies @p command to the scratch scene (it is dropped afterwards: the snapshot is the change).
Status applyTo(Scene& scratch, std::unique_ptr<Command> command) { return command->redo(scratch); }

/// The csg ancestors of @p id, nearest first.
std::vector<NodeId> csgAncestors(const Scene& scene, NodeId id) {
    std::vector<NodeId> out;
    for (const Node* n = scene.find(id); n && n->parent != kNoNode; n = scene.find(n->parent))
        if (const Node* p = scene.find(n->parent); p && p->type == "csg") out.push_back(p->id);
    return out;
}

}  // namespace

Result<std::vector<Operand>> operandsOf(const Scene& scene, NodeId id) {
    auto csg = csgOperands(scene, id);
    if (!csg) return Result<std::vector<Operand>>::failureFrom(csg);
    return operandsFrom(scene, csg->operands);
}

Result<geom::CsgMesh> compute(const std::vector<Operand>& operands, geom::CsgOperation operation, double voxelSizeMm) {
    using R = Result<geom::CsgMesh>;
    if (operands.empty()) return R::failure("a CSG node needs at least one operand");
    std::vector<geom::TriangleMesh> placed;
    for (const Operand& o : operands) {
        // checkSolid on the node's own mesh, so the face index is the one the node's mesh has.
        if (auto ok = geom::checkSolid(*o.mesh, o.name); !ok) return R::failureFrom(ok);
        geom::TriangleMesh m = *o.mesh;
        geom::Matrix4 matrix;
        matrix.a = o.csgFromOperand;
        if (!(matrix == geom::Matrix4::identity())) {
            auto transform = geom::Transform::fromMatrix(matrix);
            if (!transform) return R::failure(o.name + ": its transform is not invertible");
            geom::transformMesh(m, *transform);
        }
        placed.push_back(std::move(m));
    }
    geom::CsgMesh acc;
    acc.mesh = std::move(placed.front());
    acc.voxelSizeMm = voxelSizeMm;
    geom::CsgOptions options;
    options.voxelSizeMm = voxelSizeMm;
    options.checkInputs = false;  // checked above (the intermediate results are closed by construction)
    for (std::size_t i = 1; i < placed.size(); ++i) {
        auto step = geom::meshCsg(acc.mesh, placed[i], operation, options);
        if (!step) return R::failureFrom(step);
        acc.mesh = std::move(step->mesh);
        acc.errorBoundMm += step->errorBoundMm;  // each fold re-meshes: the bounds add up
    }
    return acc;
}

double defaultVoxelSize(const std::vector<Operand>& operands) {
    geom::Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    double area = 0;
    for (const Operand& o : operands) {
        geom::TriangleMesh m = *o.mesh;
        geom::Matrix4 matrix;
        matrix.a = o.csgFromOperand;
        if (auto t = geom::Transform::fromMatrix(matrix)) geom::transformMesh(m, *t);
        const geom::Bounds b = geom::bounds(m);
        if (b.empty) continue;
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], b.min[k]);
            hi[k] = std::max(hi[k], b.max[k]);
        }
        area += geom::surfaceAreaMm2(m);
    }
    const double edge = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.0});
    if (!(edge > 0)) return 0.5;
    double voxel = edge / 100;
    // Narrow bands hold about (area / voxel²) · 2 · half band voxels; keep them to a quarter of
    // the guard (both operands' grids and the result are alive at once).
    const geom::CsgOptions guard;
    const double budget = static_cast<double>(guard.maxActiveVoxels) / 4;
    const double needed = std::sqrt(area * 2 * guard.halfBandVoxels / budget);
    voxel = std::max(voxel, needed);
    const double scale = std::pow(10.0, std::floor(std::log10(voxel)) - 2);
    return std::round(voxel / scale) * scale;
}

Scene detachedCopy(const Scene& scene) {
    Scene copy = scene.detachedCopy();
    copy.setNodeTypes(nullptr);  // untyped: callers that want edits checked set the types
    return copy;
}

}  // namespace csg

using namespace csg;

CsgEditor::CsgEditor(PluginPanels& panels, QWidget* parent) : QDockWidget(tr("CSG node"), parent), m_panels(panels) {
    setObjectName("csgEditorDock");
    auto* content = new QWidget(this);
    auto* layout = new QVBoxLayout(content);
    layout->setContentsMargins(4, 4, 4, 4);
    m_hint = new QLabel(tr("Select a csg node in the Scene dock to edit it, or select two or more nodes there and Combine them."), content);
    m_hint->setWordWrap(true);
    m_form = new QWidget(content);
    auto* form = new QFormLayout(m_form);
    form->setContentsMargins(0, 0, 0, 0);
    m_operation = new QComboBox(m_form);
    m_operation->setObjectName("csgOperation");
    m_operation->addItems({"union", "merge", "intersection", "difference"});
    m_operation->setToolTip(tr("union keeps every operand's surface (a transparent union shows the inner ones); merge is the one "
                               "boundary of the same solid, without inner surfaces (POV-Ray's union and merge)"));
    m_voxel = new QDoubleSpinBox(m_form);
    m_voxel->setObjectName("csgVoxel");
    m_voxel->setDecimals(4);
    m_voxel->setRange(0.0001, 1000);
    m_voxel->setSuffix(" mm");
    m_voxel->setToolTip(tr("Level-set voxel size: the surface lies within √3/2 of it of the exact result"));
    m_operands = new QListWidget(m_form);
    m_operands->setObjectName("csgOperands");
    m_operands->setToolTip(tr("The operands in order: the result is ((1st ∘ 2nd) ∘ 3rd) …; order matters for difference"));
    m_up = new QPushButton(tr("Up"), m_form);
    m_up->setObjectName("csgUp");
    m_down = new QPushButton(tr("Down"), m_form);
    m_down->setObjectName("csgDown");
    auto* order = new QHBoxLayout;
    order->addWidget(m_up);
    order->addWidget(m_down);
    order->addStretch(1);
    m_status = new QLabel(m_form);
    m_status->setObjectName("csgStatus");
    m_status->setWordWrap(true);
    m_apply = new QPushButton(tr("Apply"), m_form);
    m_apply->setObjectName("csgApply");
    m_apply->setToolTip(tr("Commit the operation, voxel size and order with the recomputed mesh (one undo step)"));
    m_ungroup = new QPushButton(tr("Ungroup"), m_form);
    m_ungroup->setObjectName("csgUngroup");
    m_ungroup->setToolTip(tr("Dissolve the csg node into its operands, visible again (undoable)"));
    auto* actions = new QHBoxLayout;
    actions->addWidget(m_apply);
    actions->addWidget(m_ungroup);
    actions->addStretch(1);
    form->addRow(tr("Operation"), m_operation);
    form->addRow(tr("Voxel size"), m_voxel);
    form->addRow(tr("Operands"), m_operands);
    form->addRow(QString(), order);
    form->addRow(m_status);
    form->addRow(actions);
    layout->addWidget(m_hint);
    layout->addWidget(m_form);
    layout->addStretch(1);
    setWidget(content);
    m_form->hide();

    connect(m_operation, &QComboBox::currentTextChanged, this, [this] { requestPreview(); });
    connect(m_voxel, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { requestPreview(); });
    connect(m_operands, &QListWidget::currentRowChanged, this, [this] { updateButtons(); });
    connect(m_up, &QPushButton::clicked, this, [this] { moveOperand(m_operands->currentRow(), -1); });
    connect(m_down, &QPushButton::clicked, this, [this] { moveOperand(m_operands->currentRow(), +1); });
    connect(m_apply, &QPushButton::clicked, this, [this] { report(tr("Cannot apply the CSG edit"), apply()); });
    connect(m_ungroup, &QPushButton::clicked, this, [this] { report(tr("Cannot ungroup"), ungroup(m_node)); });
    connect(&m_panels, &PluginPanels::sceneChanged, this, &CsgEditor::onSceneChanged);
}

CsgEditor::~CsgEditor() {
    m_pendingJob = nullptr;
    if (m_worker.joinable()) m_worker.join();
}

void CsgEditor::report(const QString& title, const Status& status) {
    if (!status) m_panels.showError(title, QString::fromStdString(status.errorText()));
}

Result<NodeId> CsgEditor::combine(const std::vector<NodeId>& ids, geom::CsgOperation operation) {
    using R = Result<NodeId>;
    const Scene& scene = *m_panels.scene();
    if (m_panels.running() || m_blocking) return R::failure("a computation is in progress; combine when it is over");
    if (ids.size() < 2) return R::failure("select two or more nodes with meshes to combine");
    std::set<NodeId> seen;
    for (NodeId id : ids) {
        const Node* n = scene.find(id);
        if (!n) return R::failure("no node " + std::to_string(id));
        if (id == scene.rootId()) return R::failure("the scene's root cannot be an operand");
        if (!seen.insert(id).second) return R::failure(describe(*n) + " is selected twice");
        if (!n->mesh || n->mesh->triangleCount() == 0)
            return R::failure(describe(*n) + " has no mesh, so it cannot be a CSG operand (a primitive, mesh or csg node is needed)");
        if (auto up = csgAncestors(scene, id); !up.empty())
            return R::failure(describe(*n) + " is already an operand of " + describe(scene.node(up.front())) + "; ungroup that first");
    }
    for (NodeId a : ids)
        for (NodeId b : ids)
            if (a != b && scene.isInSubtree(a, b))
                return R::failure(describe(scene.node(a)) + " is inside " + describe(scene.node(b)) + "; they cannot both be operands");

    // The csg node takes the first operand's place (identity transform there); the operands keep
    // their world placement: csg-from-operand = inverse(world of the new parent) · world of the operand.
    const NodeId parent = scene.node(ids.front()).parent;
    const auto& siblings = scene.node(parent).children;
    const std::size_t index = static_cast<std::size_t>(std::find(siblings.begin(), siblings.end(), ids.front()) - siblings.begin());
    auto parentWorld = worldTransform(scene, parent);
    if (!parentWorld) return R::failureFrom(parentWorld);
    std::vector<Operand> operands;
    for (NodeId id : ids) {
        auto world = worldTransform(scene, id);
        if (!world) return R::failureFrom(world);
        operands.push_back({describe(scene.node(id)), scene.node(id).mesh, (parentWorld->inverse() * *world).matrix().a});
    }
    const double voxel = defaultVoxelSize(operands);

    const std::uint64_t revision = scene.revision();
    std::optional<Result<geom::CsgMesh>> result;
    runBlocking([&] { result = compute(operands, operation, voxel); });
    if (!*result) return R::failureFrom(*result);
    if (scene.revision() != revision) return R::failure("the scene changed while the CSG was computed; nothing was combined");

    // The name: "<operation> N", N one more than the highest such name.
    const std::string op = csgOperationName(operation);
    int number = 0;
    for (NodeId id : scene.nodeIds()) {
        const std::string& name = scene.node(id).name;
        if (name.rfind(op + " ", 0) == 0) {
            try {
                number = std::max(number, std::stoi(name.substr(op.size() + 1)));
            } catch (...) {
            }
        }
    }
    const std::string name = op + " " + std::to_string(number + 1);

    Scene scratch = detachedCopy(scene);
    scratch.setNodeTypes(&m_panels.nodeTypes());
    auto mesh = std::make_shared<const geom::TriangleMesh>(std::move((*result)->mesh));
    auto add = std::make_unique<AddNodeCommand>(
        singleNode("csg", name, {{"operation", Value(op)}, {"voxel_size", Value(voxel)}}, mesh), parent, index);
    if (auto ok = applyTo(scratch, std::move(add)); !ok) return R::failureFrom(ok);
    NodeId csgId = kNoNode;
    for (NodeId id : scratch.node(parent).children)
        if (!scene.contains(id)) csgId = id;
    ISOLAB_CHECK(csgId != kNoNode);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (auto ok = applyTo(scratch, std::make_unique<MoveNodeCommand>(ids[i], csgId)); !ok) return R::failureFrom(ok);
        geom::Matrix4 local;
        local.a = operands[i].csgFromOperand;
        if (auto ok = applyTo(scratch, std::make_unique<SetPropertyCommand>(ids[i], "transform", Value(toValue(local)))); !ok) return R::failureFrom(ok);
        if (auto ok = applyTo(scratch, std::make_unique<SetPropertyCommand>(ids[i], "visible", Value(false))); !ok) return R::failureFrom(ok);
    }
    auto command = std::make_unique<ReplaceSceneCommand>(scratch.state(), "Combine: " + name);
    if (auto ok = m_panels.push(std::move(command)); !ok) return R::failureFrom(ok);
    return csgId;
}

void CsgEditor::runBlocking(const std::function<void()>& job) {
    m_blocking = true;
    updateButtons();
    QEventLoop loop;
    std::thread worker([&] {
        job();
        QMetaObject::invokeMethod(&loop, "quit", Qt::QueuedConnection);
    });
    loop.exec();
    worker.join();
    m_blocking = false;
    updateButtons();
}

void CsgEditor::setNode(NodeId id) {
    const Node* n = m_panels.scene()->find(id);
    if (!n || n->type != "csg") id = kNoNode;
    if (m_node != kNoNode && m_node != id) m_panels.setLivePreview(m_node, nullptr);
    if (id == m_node && id != kNoNode) return;
    m_node = id;
    loadFromNode();
}

void CsgEditor::loadFromNode() {
    ++m_generation;  // a preview still computing is stale now
    m_pendingJob = nullptr;
    m_previewStatus.clear();
    const Node* n = m_panels.scene()->find(m_node);
    m_hint->setVisible(!n);
    m_form->setVisible(n != nullptr);
    if (!n) {
        m_loaded.reset();
        m_order.clear();
        return;
    }
    m_panels.setLivePreview(m_node, nullptr);
    m_loading = true;
    m_loaded = *n;
    m_operation->setCurrentText(QString::fromStdString(textOf(*n, "operation", "union")));
    m_voxel->setValue(realOf(*n, "voxel_size", 0.5));
    m_order = operandIds(*m_panels.scene(), m_node);
    m_operands->clear();
    for (NodeId c : m_order) m_operands->addItem(QString::fromStdString(describe(m_panels.scene()->node(c))));
    m_loading = false;
    m_status->setText(tr("Editing %1").arg(QString::fromStdString(describe(*n))));
    updateButtons();
}

std::string CsgEditor::operationName() const { return m_operation->currentText().toStdString(); }

geom::CsgOperation CsgEditor::operation() const { return parseCsgOperation(m_operation->currentText().toStdString()).value_or(geom::CsgOperation::Union); }

double CsgEditor::voxelSize() const { return m_voxel->value(); }

void CsgEditor::setOperation(geom::CsgOperation operation) { m_operation->setCurrentText(QString::fromStdString(csgOperationName(operation))); }

void CsgEditor::setVoxelSize(double mm) { m_voxel->setValue(mm); }

void CsgEditor::moveOperand(int index, int delta) {
    const int to = index + delta;
    if (index < 0 || to < 0 || index >= static_cast<int>(m_order.size()) || to >= static_cast<int>(m_order.size())) return;
    std::swap(m_order[static_cast<std::size_t>(index)], m_order[static_cast<std::size_t>(to)]);
    QListWidgetItem* item = m_operands->takeItem(index);
    m_operands->insertItem(to, item);
    m_operands->setCurrentRow(to);
    requestPreview();
}

bool CsgEditor::previewBusy() const { return m_previewRunning || m_pendingJob != nullptr; }

QString CsgEditor::previewStatus() const { return m_previewStatus; }

void CsgEditor::updateButtons() {
    const int row = m_operands->currentRow();
    m_up->setEnabled(!m_blocking && row > 0);
    m_down->setEnabled(!m_blocking && row >= 0 && row + 1 < m_operands->count());
    m_apply->setEnabled(!m_blocking && m_node != kNoNode);
    m_ungroup->setEnabled(!m_blocking && m_node != kNoNode);
}

void CsgEditor::requestPreview() {
    if (m_loading || m_node == kNoNode || !m_loaded) return;
    const std::uint64_t generation = ++m_generation;
    m_pendingJob = nullptr;
    // (union and merge are the same solid, so the same mesh: only the views draw them apart)
    const bool unchanged = operation() == parseCsgOperation(textOf(*m_loaded, "operation", "union")) &&
                           voxelSize() == realOf(*m_loaded, "voxel_size", 0.5) && m_order == operandIds(*m_panels.scene(), m_node);
    if (unchanged) {  // back to the node's own values: its mesh is the preview
        m_panels.setLivePreview(m_node, nullptr);
        m_previewStatus.clear();
        m_status->setText(tr("Editing %1").arg(QString::fromStdString(describe(*m_loaded))));
        if (!m_previewRunning) emit previewFinished();
        return;
    }
    auto operands = operandsFrom(*m_panels.scene(), m_order);
    if (!operands) {
        onPreviewDone(generation, Result<geom::CsgMesh>::failureFrom(operands));
        return;
    }
    const geom::CsgOperation op = operation();
    const double voxel = voxelSize();
    m_status->setText(tr("Computing the preview…"));
    QPointer<CsgEditor> self(this);
    auto job = [self, generation, list = std::move(*operands), op, voxel] {
        auto result = compute(list, op, voxel);
        if (self)
            QMetaObject::invokeMethod(self.data(), [self, generation, r = std::move(result)]() mutable {
                if (self) self->onPreviewDone(generation, std::move(r));
            }, Qt::QueuedConnection);
    };
    if (m_previewRunning) m_pendingJob = job;
    else startWorker(job);
}

void CsgEditor::startWorker(std::function<void()> job) {
    if (m_worker.joinable()) m_worker.join();
    m_previewRunning = true;
    m_worker = std::thread(std::move(job));
}

void CsgEditor::onPreviewDone(std::uint64_t generation, Result<geom::CsgMesh> result) {
    if (m_worker.joinable() && m_previewRunning) {
        m_worker.join();
        m_previewRunning = false;
    }
    if (m_pendingJob) {  // a newer request waits: this result is stale
        auto job = std::move(m_pendingJob);
        m_pendingJob = nullptr;
        startWorker(std::move(job));
        return;
    }
    if (generation != m_generation || m_node == kNoNode) {
        if (!m_previewRunning) emit previewFinished();
        return;
    }
    if (!result) {
        m_previewStatus = QString::fromStdString(result.errorText());
        m_status->setText(tr("Preview failed: %1").arg(m_previewStatus));
        m_panels.setLivePreview(m_node, nullptr);
    } else {
        m_previewStatus = tr("preview: %1 triangles, error bound %2 mm").arg(result->mesh.triangleCount()).arg(result->errorBoundMm, 0, 'g', 3);
        m_status->setText(tr("Preview (not applied): %1 triangles, within %2 mm").arg(result->mesh.triangleCount()).arg(result->errorBoundMm, 0, 'g', 3));
        m_panels.setLivePreview(m_node, std::make_shared<const geom::TriangleMesh>(std::move(result->mesh)));
    }
    emit previewFinished();
}

Status CsgEditor::recomputeAncestors(Scene& scratch, NodeId from, std::vector<std::pair<NodeId, std::shared_ptr<const geom::TriangleMesh>>>* changes) {
    for (NodeId up : csgAncestors(scratch, from)) {
        const Node& n = scratch.node(up);
        auto csg = csgOperands(scratch, up);
        if (!csg) return Status::failureFrom(csg);
        auto operands = operandsFrom(scratch, csg->operands);
        if (!operands) return Status::failure(describe(n) + " cannot be recomputed: " + operands.errorText());
        const auto op = csg->operation;
        const double voxel = realOf(n, "voxel_size", 0.5);
        std::optional<Result<geom::CsgMesh>> result;
        runBlocking([&] { result = compute(*operands, op, voxel); });
        if (!*result) return Status::failure(describe(n) + " cannot be recomputed: " + result->errorText());
        auto mesh = std::make_shared<const geom::TriangleMesh>(std::move((*result)->mesh));
        ISOLAB_CHECK(scratch.setMesh(up, mesh).ok());
        if (changes) changes->emplace_back(up, mesh);
    }
    return Ok{};
}

Status CsgEditor::apply() {
    if (m_node == kNoNode) return Status::failure("no csg node is being edited");
    if (m_blocking || m_panels.running()) return Status::failure("a computation is in progress");
    const Scene& scene = *m_panels.scene();
    const NodeId id = m_node;
    auto operands = operandsFrom(scene, m_order);
    if (!operands) return Status::failureFrom(operands);
    const geom::CsgOperation op = operation();
    const double voxel = voxelSize();
    const std::uint64_t revision = scene.revision();
    std::optional<Result<geom::CsgMesh>> result;
    runBlocking([&] { result = compute(*operands, op, voxel); });
    if (!*result) return Status::failureFrom(*result);
    if (scene.revision() != revision || m_node != id) return Status::failure("the scene changed while the CSG was computed; nothing was applied");

    Scene scratch = detachedCopy(scene);
    scratch.setNodeTypes(&m_panels.nodeTypes());
    const Node& node = scene.node(id);
    if (auto ok = applyTo(scratch, std::make_unique<SetPropertyCommand>(id, "operation", Value(operationName()))); !ok) return ok;
    if (auto ok = applyTo(scratch, std::make_unique<SetPropertyCommand>(id, "voxel_size", Value(voxel))); !ok) return ok;
    for (NodeId c : m_order)  // the operands at the end in the form's order (materials etc. stay first)
        if (auto ok = applyTo(scratch, std::make_unique<MoveNodeCommand>(c, id)); !ok) return ok;
    ISOLAB_CHECK(scratch.setMesh(id, std::make_shared<const geom::TriangleMesh>(std::move((*result)->mesh))).ok());
    if (auto ok = recomputeAncestors(scratch, id, nullptr); !ok) return ok;
    if (scene.revision() != revision) return Status::failure("the scene changed while the CSG was computed; nothing was applied");
    const std::string text = "Edit csg '" + node.name + "'";
    return m_panels.push(std::make_unique<ReplaceSceneCommand>(scratch.state(), text));
}

Status CsgEditor::ungroup(NodeId id) {
    const Scene& scene = *m_panels.scene();
    const Node* n = scene.find(id);
    if (!n || n->type != "csg") return Status::failure("select a csg node to ungroup");
    if (m_blocking || m_panels.running()) return Status::failure("a computation is in progress");
    const std::uint64_t revision = scene.revision();
    const NodeId parent = n->parent;
    const auto& siblings = scene.node(parent).children;
    std::size_t index = static_cast<std::size_t>(std::find(siblings.begin(), siblings.end(), id) - siblings.begin());
    auto csgLocal = localTransform(*n);
    if (!csgLocal) return Status::failureFrom(csgLocal);
    Scene scratch = detachedCopy(scene);
    scratch.setNodeTypes(&m_panels.nodeTypes());
    // The children go after the csg node, in order, placed where they were in the world.
    for (NodeId c : n->children) {
        const Node& child = scene.node(c);
        auto childLocal = localTransform(child);
        if (!childLocal) return Status::failureFrom(childLocal);
        if (auto ok = applyTo(scratch, std::make_unique<MoveNodeCommand>(c, parent, ++index)); !ok) return ok;
        if (auto ok = applyTo(scratch, std::make_unique<SetPropertyCommand>(c, "transform", Value(toValue((*csgLocal * *childLocal).matrix())))); !ok) return ok;
        if (isCsgOperand(child))
            if (auto ok = applyTo(scratch, std::make_unique<SetPropertyCommand>(c, "visible", Value(true))); !ok) return ok;
    }
    if (auto ok = applyTo(scratch, std::make_unique<RemoveNodeCommand>(id)); !ok) return ok;
    if (!n->children.empty())
        if (auto ok = recomputeAncestors(scratch, n->children.front(), nullptr); !ok) return ok;  // an enclosing csg node
    if (scene.revision() != revision) return Status::failure("the scene changed while the CSG was computed; nothing was ungrouped");
    return m_panels.push(std::make_unique<ReplaceSceneCommand>(scratch.state(), "Ungroup '" + n->name + "'"));
}

Status CsgEditor::appendAncestorUpdates(Scene& after, NodeId changed, MacroCommand& macro) {
    std::vector<std::pair<NodeId, std::shared_ptr<const geom::TriangleMesh>>> changes;
    if (auto ok = recomputeAncestors(after, changed, &changes); !ok) return ok;
    for (auto& [id, mesh] : changes) macro.add(std::make_unique<SetMeshCommand>(id, mesh));
    return Ok{};
}

Status CsgEditor::removeOperand(NodeId id) {
    const Scene& scene = *m_panels.scene();
    const Node* n = scene.find(id);
    if (!n || id == scene.rootId()) return Status::failure("no node " + std::to_string(id) + " to delete");
    if (m_blocking || m_panels.running()) return Status::failure("a computation is in progress");
    const auto ancestors = csgAncestors(scene, id);
    if (ancestors.empty()) return Status::failure(describe(*n) + " is not a CSG operand");
    const NodeId parent = n->parent;
    if (operandIds(scene, parent).size() == 1 && scene.node(parent).type == "csg")
        return Status::failure(describe(*n) + " is the last operand of " + describe(scene.node(parent)) + "; delete or ungroup that instead");
    const std::uint64_t revision = scene.revision();
    Scene scratch = detachedCopy(scene);
    scratch.setNodeTypes(&m_panels.nodeTypes());
    if (auto ok = applyTo(scratch, std::make_unique<RemoveNodeCommand>(id)); !ok) return ok;
    // The nearest csg ancestor's operands changed: recompute it and those above it.
    const NodeId nearest = ancestors.front();
    auto csg = csgOperands(scratch, nearest);
    if (!csg) return Status::failureFrom(csg);
    auto operands = operandsFrom(scratch, csg->operands);
    if (!operands) return Status::failureFrom(operands);
    const Node& c = scratch.node(nearest);
    const auto op = csg->operation;
    std::optional<Result<geom::CsgMesh>> result;
    runBlocking([&] { result = compute(*operands, op, realOf(c, "voxel_size", 0.5)); });
    if (!*result) return Status::failure(describe(c) + " cannot be recomputed: " + result->errorText());
    ISOLAB_CHECK(scratch.setMesh(nearest, std::make_shared<const geom::TriangleMesh>(std::move((*result)->mesh))).ok());
    if (auto ok = recomputeAncestors(scratch, nearest, nullptr); !ok) return ok;
    if (scene.revision() != revision) return Status::failure("the scene changed while the CSG was computed; nothing was deleted");
    return m_panels.push(std::make_unique<ReplaceSceneCommand>(scratch.state(), "Remove '" + n->name + "'"));
}

bool CsgEditor::hasCsgAncestor(const Scene& scene, NodeId id) { return !csgAncestors(scene, id).empty(); }

void CsgEditor::onSceneChanged() {
    if (m_node == kNoNode) return;
    const Node* n = m_panels.scene()->find(m_node);
    if (!n || n->type != "csg") {
        m_node = kNoNode;
        loadFromNode();
        return;
    }
    // Reload when the node itself changed (an undo, an apply, an operand edit).
    if (!m_loaded || n->properties != m_loaded->properties || n->children != m_loaded->children || n->mesh != m_loaded->mesh ||
        n->name != m_loaded->name) {
        loadFromNode();
    } else {
        for (int i = 0; i < m_operands->count(); ++i)
            if (const Node* c = m_panels.scene()->find(m_order[static_cast<std::size_t>(i)])) m_operands->item(i)->setText(QString::fromStdString(describe(*c)));
    }
}

}  // namespace isolab::app
