// PluginPanels: the plugins' panels docked in the window, their menu, the status-bar progress and cancel, errors.
#include "PluginPanels.h"

#include <QAction>
#include <QDockWidget>
#include <QHBoxLayout>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QStatusBar>
#include <QVBoxLayout>

#include "core/Document.h"
#include "CsgEditor.h"
#include "SplineEditor.h"
#include "docks/PoseEditor.h"
#include "views/SurfaceView.h"
#include "SubdivisionEditor.h"
#include "TimelineDock.h"
#include "PluginPanelsDetail.h"
#include "SceneDock.h"
#include "isolab/builtin/BuiltinAlgorithms.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/spec/AlgorithmPanel.h"

namespace isolab::app {

using namespace plugin;

namespace {

/// The panel factories of sharedPluginHost()'s plugins, loaded once per process (after the host,
/// so destroyed before it unloads the plugins). The host gets the built-in algorithms first, as
/// isolab-cli's does, so both offer the same algorithms and refuse the same plugins.
PanelRegistry& panelRegistry() {
    static PanelRegistry* registry = [] {
        PluginHost& host = sharedPluginHost();
        builtin::addBuiltinAlgorithms(host);
        host.loadDefaultPlugins();
        static PanelRegistry panels;
        panels.load(host);
        return &panels;
    }();
    return *registry;
}

/// Generated panels of the built-in algorithms: the parameter tables of isolab-cli's info, iso,
/// slice and implicit verbs as forms (GUI/CLI parity). The Volume menu's own panels stay the live
/// way to work on the open volume; these run on any file, the open volume's path filled in.
std::vector<std::unique_ptr<PanelFactory>> makeBuiltinPanels() {
    std::vector<std::unique_ptr<PanelFactory>> panels;
    panels.push_back(std::make_unique<spec::AlgorithmPanelFactory>("volume.info", QObject::tr("Volume information (file)")));
    panels.push_back(std::make_unique<spec::AlgorithmPanelFactory>("volume.iso", QObject::tr("Isosurface (file)")));
    panels.push_back(std::make_unique<spec::AlgorithmPanelFactory>("volume.slice", QObject::tr("Slice image (file)")));
    panels.push_back(std::make_unique<spec::AlgorithmPanelFactory>("volume.implicit", QObject::tr("Implicit surface spec")));
    return panels;
}

}  // namespace

PluginPanels::PluginPanels(QMainWindow* window, Document& document, SurfaceView* view, QUndoStack* undo, QLabel* statusText,
                           QDockWidget* tabWith)
    : QObject(window), m_window(window), m_view(view), m_undo(undo), m_statusText(statusText), m_scene(document.scene()) {
    PanelRegistry& panels = panelRegistry();
    // The registry's node types, each able to record the panel run that made a node.
    for (const std::string& name : registry().nodeTypes().names()) {
        NodeTypeSpec spec = *registry().nodeTypes().find(name);
        const auto known = allProperties(spec);  // (no-ops once the API declares them for every node)
        if (!findParameter(known, kAlgorithmProperty))
            spec.properties.push_back(param::text(kAlgorithmProperty).makeOptional().withHelp("the algorithm id of the panel run that made the node"));
        if (!findParameter(known, kParametersProperty))
            spec.properties.push_back(param::text(kParametersProperty).makeOptional().withHelp("that run's parameter values, a JSON object"));
        ISOLAB_CHECK(m_types.add(std::move(spec)).ok());
    }
    m_scene.setNodeTypes(&m_types);
    // Observers are told synchronously, often in the middle of a command: views refresh once the
    // event loop runs again.
    m_observer = m_scene.addObserver([this](NodeId) {
        if (m_notifyPending) return;
        m_notifyPending = true;
        QMetaObject::invokeMethod(this, [this] { onSceneChanged(); }, Qt::QueuedConnection);
    });
    m_reportError = [this](const QString& title, const QString& text) { QMessageBox::warning(m_window, title, text); };

    m_menu = new QMenu(tr("Plugin &panels"), window);
    QDockWidget* first = nullptr;
    m_builtinPanels = makeBuiltinPanels();
    std::vector<const PanelFactory*> factories;
    for (const auto& factory : panels.factories()) factories.push_back(factory.get());
    for (const auto& factory : m_builtinPanels)
        if (registry().algorithm(factory->algorithmId())) factories.push_back(factory.get());
    for (const PanelFactory* factory : factories) {
        auto* dock = new QDockWidget(factory->title(), window);
        dock->setObjectName(QString::fromStdString("plugin:" + factory->algorithmId()));
        QWidget* panel = factory->createPanel(*this, dock);
        if (!panel) {  // the compute module did not load
            delete dock;
            continue;
        }
        // Above the panel: "Editing <name>", Apply and New, shown while the panel edits a node.
        const std::string algorithmId = factory->algorithmId();
        auto* container = new QWidget(dock);
        auto* layout = new QVBoxLayout(container);
        layout->setContentsMargins(0, 0, 0, 0);
        Editor editor;
        editor.header = new QWidget(container);
        editor.header->setObjectName("editHeader");
        auto* headerLayout = new QHBoxLayout(editor.header);
        editor.label = new QLabel(editor.header);
        editor.label->setObjectName("editing");
        auto* applyButton = new QPushButton(tr("Apply"), editor.header);
        applyButton->setObjectName("apply");
        applyButton->setToolTip(tr("Replace the edited node's mesh and parameters (one undo step)"));
        auto* newButton = new QPushButton(tr("New"), editor.header);
        newButton->setObjectName("new");
        newButton->setToolTip(tr("Stop editing: Preview and Run add new nodes again"));
        headerLayout->addWidget(editor.label, 1);
        headerLayout->addWidget(applyButton);
        headerLayout->addWidget(newButton);
        editor.header->hide();
        connect(applyButton, &QPushButton::clicked, this, [this, algorithmId] { (void)apply(algorithmId); });  // run() reports errors
        connect(newButton, &QPushButton::clicked, this, [this, algorithmId] { stopEditing(algorithmId); });
        m_editors[algorithmId] = editor;
        auto* scroll = new QScrollArea(container);
        scroll->setWidgetResizable(true);
        scroll->setFrameShape(QFrame::NoFrame);
        scroll->setWidget(panel);
        layout->addWidget(editor.header);
        layout->addWidget(scroll, 1);
        dock->setWidget(container);
        window->addDockWidget(Qt::RightDockWidgetArea, dock);
        if (QDockWidget* other = first ? first : tabWith) window->tabifyDockWidget(other, dock);
        if (!first) first = dock;
        dock->hide();
        m_menu->addAction(dock->toggleViewAction());
        m_docks.push_back(dock);
        m_dockOf[factory->algorithmId()] = dock;
    }
    m_menu->setEnabled(!m_docks.empty());
    if (m_docks.empty()) m_menu->setToolTip(tr("No loaded plugin has a panel (Help > Plugins lists them)"));

    m_progress = new QProgressBar(window);
    m_progress->setRange(0, 1000);
    m_progress->setMaximumWidth(200);
    m_progress->hide();
    m_cancelButton = new QPushButton(tr("Cancel plugin"), window);
    m_cancelButton->setObjectName("cancelPluginRun");
    m_cancelButton->hide();
    connect(m_cancelButton, &QPushButton::clicked, this, &PluginPanels::cancel);
    window->statusBar()->addPermanentWidget(m_progress);
    window->statusBar()->addPermanentWidget(m_cancelButton);

    m_csgEditor = new CsgEditor(*this, window);
    window->addDockWidget(Qt::LeftDockWidgetArea, m_csgEditor);
    m_csgEditor->hide();
    m_splineEditor = new SplineEditor(*this, view, window);
    window->addDockWidget(Qt::LeftDockWidgetArea, m_splineEditor);
    m_splineEditor->hide();
    m_subdivisionEditor = new SubdivisionEditor(*this, view, window);
    window->addDockWidget(Qt::LeftDockWidgetArea, m_subdivisionEditor);
    m_subdivisionEditor->hide();
    m_sceneDock = new SceneDock(*this, window);
    window->addDockWidget(Qt::LeftDockWidgetArea, m_sceneDock);
    m_sceneDock->hide();
    m_timeline = new TimelineDock(*this, window);
    window->addDockWidget(Qt::BottomDockWidgetArea, m_timeline);
    m_timeline->hide();
    connect(m_timeline, &TimelineDock::timeChanged, this, &PluginPanels::setTime);
    m_poseEditor = new PoseEditor(*this, view, window);
    window->addDockWidget(Qt::LeftDockWidgetArea, m_poseEditor);
    m_poseEditor->hide();
    // A click on a model in the 3-D view selects its node (and so opens its editor dock).
    if (view)
        connect(view, &SurfaceView::modelClicked, this, [this](int id) {
            if (!m_scene.find(static_cast<NodeId>(id))) return;
            m_sceneDock->show();
            m_sceneDock->selectNode(static_cast<NodeId>(id));
        });
    m_openSceneAction = new QAction(tr("Open Sc&ene…"), this);
    m_openSceneAction->setObjectName("openScene");
    m_openSceneAction->setToolTip(tr("Open a scene file as the document's scene: its volume, isosurfaces and models (undoable)"));
    connect(m_openSceneAction, &QAction::triggered, this, [this] { openSceneDialog(); });
    m_saveSceneAction = new QAction(tr("Save Scene &As…"), this);
    m_saveSceneAction->setObjectName("saveScene");
    m_saveSceneAction->setToolTip(tr("Write the document's scene (the volume, its isosurfaces and every model) as a scene file (isolab-scene JSON)"));
    connect(m_saveSceneAction, &QAction::triggered, this, [this] { saveSceneDialog(); });
}

PluginPanels::~PluginPanels() {
    cancel();
    m_scene.removeObserver(m_observer);
}

const Registry& PluginPanels::registry() const { return sharedPluginHost().registry(); }

QDockWidget* PluginPanels::dockFor(const std::string& algorithmId) const {
    auto it = m_dockOf.find(algorithmId);
    return it == m_dockOf.end() ? nullptr : it->second;
}

NodeId PluginPanels::previewOf(const std::string& algorithmId) const {
    auto it = m_previews.find(algorithmId);
    return it == m_previews.end() ? kNoNode : it->second;
}

void PluginPanels::cancel() {
    if (m_context) m_context->cancel();
}

void PluginPanels::setBusy(bool busy) {
    m_running = busy;
    m_progress->setValue(0);
    m_progress->setVisible(busy);
    m_cancelButton->setVisible(busy);
    // No second run and no edits of the panels while one runs (the panel waits in run()).
    for (QDockWidget* dock : m_docks) dock->widget()->setEnabled(!busy);
}

void PluginPanels::fail(const QString& title, const QString& text) {
    if (m_quiet) {
        if (m_statusText) m_statusText->setText(title + QStringLiteral(": ") + text);
        return;
    }
    if (m_statusText) m_statusText->setText(title);
    if (m_reportError) m_reportError(title, text);
}

Result<std::map<std::string, Value>> PluginPanels::runQuietly(const std::string& algorithmId, const ParameterValues& values) {
    const bool before = m_quiet;
    m_quiet = true;
    auto result = run(algorithmId, values);
    m_quiet = before;
    return result;
}

}  // namespace isolab::app
