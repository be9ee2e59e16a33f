// The "Timeline" dock (TimelineDock.h).
#include "docks/TimelineDock.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "docks/CurveEditor.h"
#include "docks/PluginPanels.h"
#include "isolab/plugin/SceneKeys.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::app {

using namespace plugin;

namespace {
constexpr int kSliderSteps = 10000;
constexpr double kDefaultEnd = 10;
const char* const kInterpolations[] = {"step", "linear", "catmull-rom", "kochanek-bartels", "bezier"};
}  // namespace

TimelineDock::TimelineDock(PluginPanels& panels, QWidget* parent) : QDockWidget(tr("Timeline"), parent), m_panels(panels) {
    setObjectName("timelineDock");
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);

    // Row 1: transport, the slider and the time; row 2: the range and the keys of the selected node.
    auto* transport = new QHBoxLayout;
    m_playButton = new QToolButton(body);
    m_playButton->setObjectName("timelinePlay");
    m_playButton->setText(tr("Play"));
    m_playButton->setCheckable(true);
    m_playButton->setToolTip(tr("Play the animation at real speed (pause with a second click)"));
    m_loop = new QCheckBox(tr("Loop"), body);
    m_loop->setObjectName("timelineLoop");
    m_loop->setChecked(true);
    m_previous = new QToolButton(body);
    m_previous->setText(tr("◀ Key"));
    m_previous->setToolTip(tr("The previous key of the selected node's property"));
    m_next = new QToolButton(body);
    m_next->setText(tr("Key ▶"));
    m_next->setToolTip(tr("The next key of the selected node's property"));
    m_slider = new QSlider(Qt::Horizontal, body);
    m_slider->setObjectName("timelineSlider");
    m_slider->setRange(0, kSliderSteps);
    m_slider->setToolTip(tr("Scrub through the animation"));
    m_timeBox = new QDoubleSpinBox(body);
    m_timeBox->setObjectName("timelineTime");
    m_timeBox->setDecimals(3);
    m_timeBox->setSuffix(tr(" s"));
    m_timeBox->setRange(-1e6, 1e6);
    m_timeBox->setSingleStep(1.0 / 30);
    m_timeBox->setToolTip(tr("The scene time the views show"));
    transport->addWidget(m_playButton);
    transport->addWidget(m_loop);
    transport->addWidget(m_previous);
    transport->addWidget(m_next);
    transport->addWidget(m_slider, 1);
    transport->addWidget(m_timeBox);
    layout->addLayout(transport);

    auto* keysRow = new QHBoxLayout;
    m_startBox = new QDoubleSpinBox(body);
    m_endBox = new QDoubleSpinBox(body);
    for (QDoubleSpinBox* box : {m_startBox, m_endBox}) {
        box->setDecimals(3);
        box->setRange(-1e6, 1e6);
        box->setSuffix(tr(" s"));
    }
    m_startBox->setToolTip(tr("The slider's first time (the first key when something is animated)"));
    m_endBox->setToolTip(tr("The slider's last time (the last key when something is animated)"));
    m_endBox->setValue(kDefaultEnd);
    m_property = new QComboBox(body);
    m_property->setObjectName("timelineProperty");
    m_property->setToolTip(tr("The selected node's property that Set key records"));
    m_property->setMinimumContentsLength(12);
    m_interpolation = new QComboBox(body);
    m_interpolation->setObjectName("timelineInterpolation");
    for (const char* name : kInterpolations) m_interpolation->addItem(QString::fromUtf8(name));
    m_interpolation->setToolTip(tr("How the track goes from key to key (transforms: slerp for linear, squad for the cubic kinds)"));
    m_setKey = new QPushButton(tr("Set key"), body);
    m_setKey->setObjectName("timelineSetKey");
    m_setKey->setToolTip(tr("Key the property's current value at the current time (replaces a key there)"));
    m_deleteKey = new QPushButton(tr("Delete key"), body);
    m_deleteKey->setObjectName("timelineDeleteKey");
    m_deleteKey->setToolTip(tr("Delete the property's key at the current time"));
    keysRow->addWidget(new QLabel(tr("From"), body));
    keysRow->addWidget(m_startBox);
    keysRow->addWidget(new QLabel(tr("to"), body));
    keysRow->addWidget(m_endBox);
    keysRow->addSpacing(16);
    keysRow->addWidget(new QLabel(tr("Property"), body));
    keysRow->addWidget(m_property);
    keysRow->addWidget(new QLabel(tr("Interpolation"), body));
    keysRow->addWidget(m_interpolation);
    keysRow->addWidget(m_setKey);
    keysRow->addWidget(m_deleteKey);
    keysRow->addStretch(1);
    layout->addLayout(keysRow);
    auto* statusRow = new QHBoxLayout;
    m_keysLabel = new QLabel(body);
    m_keysLabel->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    m_status = new QLabel(body);
    statusRow->addWidget(m_keysLabel, 1);
    statusRow->addWidget(m_status);
    layout->addLayout(statusRow);
    m_curves = new CurveEditor(body);
    layout->addWidget(m_curves, 1);
    setWidget(body);

    m_timer = new QTimer(this);
    m_timer->setInterval(33);
    connect(m_timer, &QTimer::timeout, this, &TimelineDock::tick);
    connect(m_playButton, &QToolButton::toggled, this, [this](bool on) { on ? play() : pause(); });
    connect(m_slider, &QSlider::valueChanged, this, [this](int v) {
        if (m_updating) return;
        setTime(startTime() + (endTime() - startTime()) * v / kSliderSteps);
    });
    connect(m_timeBox, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double t) {
        if (!m_updating) setTime(t);
    });
    for (QDoubleSpinBox* box : {m_startBox, m_endBox})
        connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double) {
            if (m_updating) return;
            setTime(m_time);
            updateKeys();
        });
    connect(m_previous, &QToolButton::clicked, this, [this] { previousKey(); });
    connect(m_next, &QToolButton::clicked, this, [this] { nextKey(); });
    connect(m_setKey, &QPushButton::clicked, this, [this] { (void)setKey(); });
    connect(m_deleteKey, &QPushButton::clicked, this, [this] { (void)deleteKey(); });
    connect(m_property, &QComboBox::currentTextChanged, this, [this](const QString&) {
        if (!m_updating) updateKeys();
    });
    connect(m_interpolation, &QComboBox::currentTextChanged, this, [this](const QString& name) {
        if (!m_updating) (void)setInterpolation(name.toStdString());
    });
    connect(m_curves, &CurveEditor::keyMoved, this, [this](double from, double to, std::vector<double> value) { (void)moveKey(from, to, value); });
    connect(m_curves, &CurveEditor::timeClicked, this, [this](double t) { setTime(t); });
    connect(m_curves, &CurveEditor::keyRequested, this, [this](double t) {
        setTime(t);
        (void)setKey();
    });
    connect(m_curves, &CurveEditor::deleteRequested, this, [this](double t) {
        setTime(t);
        (void)deleteKey();
    });
    connect(&m_panels, &PluginPanels::sceneChanged, this, &TimelineDock::onSceneChanged);
    onSceneChanged();
}

TimelineDock::~TimelineDock() = default;

double TimelineDock::startTime() const { return m_startBox->value(); }
double TimelineDock::endTime() const { return std::max(m_endBox->value(), m_startBox->value()); }

void TimelineDock::setTime(double seconds) {
    if (!std::isfinite(seconds)) return;
    const double t = std::clamp(seconds, startTime(), endTime());
    const bool changed = t != m_time;
    m_time = t;
    m_updating = true;
    const double span = endTime() - startTime();
    m_slider->setValue(span > 0 ? static_cast<int>(std::lround((t - startTime()) / span * kSliderSteps)) : 0);
    m_timeBox->setValue(t);
    m_updating = false;
    m_curves->setTime(t);
    if (changed) emit timeChanged(t);
}

void TimelineDock::play() {
    if (m_time >= endTime()) setTime(startTime());
    m_clock.start();
    m_timer->start();
    const QSignalBlocker block(m_playButton);
    m_playButton->setChecked(true);
    m_playButton->setText(tr("Pause"));
}

void TimelineDock::pause() {
    m_timer->stop();
    const QSignalBlocker block(m_playButton);
    m_playButton->setChecked(false);
    m_playButton->setText(tr("Play"));
}

bool TimelineDock::playing() const { return m_timer->isActive(); }
void TimelineDock::setLooping(bool loop) { m_loop->setChecked(loop); }

void TimelineDock::tick() {
    const double elapsed = static_cast<double>(m_clock.restart()) / 1000.0;
    advance(elapsed);
}

void TimelineDock::advance(double seconds) {
    const double span = endTime() - startTime();
    double t = m_time + seconds;
    if (t > endTime()) {
        if (m_loop->isChecked() && span > 0) {
            t = startTime() + std::fmod(t - startTime(), span);
        } else {
            t = endTime();
            pause();
        }
    }
    setTime(t);
}

void TimelineDock::setNode(NodeId id) {
    m_node = m_panels.scene()->contains(id) && m_panels.scene()->node(id).type != "animation" ? id : kNoNode;
    updateKeys();
}

void TimelineDock::setProperty(const std::string& property) {
    const int index = m_property->findText(QString::fromStdString(property));
    if (index >= 0) m_property->setCurrentIndex(index);
    updateKeys();
}

std::string TimelineDock::property() const { return m_property->currentText().toStdString(); }

std::vector<double> TimelineDock::keys() const {
    return m_node == kNoNode ? std::vector<double>{} : keyTimes(*m_panels.scene(), m_node, property());
}

Status TimelineDock::setKey() {
    if (m_node == kNoNode) return Status::failure("select a node in the Scene dock to key it");
    auto command = setKeyCommand(*m_panels.scene(), m_node, property(), m_time);
    if (!command) {
        showStatus(QString::fromStdString(command.diagnostics().front().location + ": " + command.diagnostics().front().message));
        return Status::failureFrom(command);
    }
    if (auto ok = m_panels.push(std::move(*command)); !ok) {
        showStatus(QString::fromStdString(ok.diagnostics().front().message));
        return ok;
    }
    showStatus(tr("Keyed %1 at %2 s").arg(QString::fromStdString(property())).arg(m_time, 0, 'f', 3));
    return Ok{};
}

Status TimelineDock::deleteKey() {
    if (m_node == kNoNode) return Status::failure("select a node in the Scene dock to delete its keys");
    auto command = deleteKeyCommand(*m_panels.scene(), m_node, property(), m_time);
    if (!command) {
        showStatus(QString::fromStdString(command.diagnostics().front().message));
        return Status::failureFrom(command);
    }
    if (auto ok = m_panels.push(std::move(*command)); !ok) return ok;
    showStatus(tr("Deleted the key of %1 at %2 s").arg(QString::fromStdString(property())).arg(m_time, 0, 'f', 3));
    return Ok{};
}

Status TimelineDock::moveKey(double from, double to, const std::vector<double>& value) {
    if (m_node == kNoNode) return Status::failure("select a node in the Scene dock to move its keys");
    auto command = moveKeyCommand(*m_panels.scene(), m_node, property(), from, to, value);
    if (!command) {
        showStatus(QString::fromStdString(command.diagnostics().front().message));
        updateKeys();  // the curve editor drops the drag
        return Status::failureFrom(command);
    }
    if (auto ok = m_panels.push(std::move(*command)); !ok) {
        showStatus(QString::fromStdString(ok.diagnostics().front().message));
        updateKeys();
        return ok;
    }
    showStatus(tr("Moved the key of %1 from %2 s to %3 s").arg(QString::fromStdString(property())).arg(from, 0, 'f', 3).arg(to, 0, 'f', 3));
    return Ok{};
}

bool TimelineDock::previousKey() {
    const auto k = keys();
    for (auto it = k.rbegin(); it != k.rend(); ++it)
        if (*it < m_time - kKeyTimeTolerance) return setTime(*it), true;
    return false;
}

bool TimelineDock::nextKey() {
    for (double t : keys())
        if (t > m_time + kKeyTimeTolerance) return setTime(t), true;
    return false;
}

Status TimelineDock::setInterpolation(const std::string& interpolation) {
    const NodeId track = m_node == kNoNode ? kNoNode : trackOf(*m_panels.scene(), m_node, property());
    if (track == kNoNode) return Status::failure("the property has no keys to interpolate");
    const Value* now = m_panels.scene()->node(track).property("interpolation");
    if (now && std::holds_alternative<std::string>(*now) && std::get<std::string>(*now) == interpolation) return Ok{};
    auto ok = m_panels.push(std::make_unique<SetPropertyCommand>(track, "interpolation", Value(interpolation)));
    if (!ok) showStatus(QString::fromStdString(ok.diagnostics().front().message));
    return ok;
}

QString TimelineDock::statusText() const { return m_status->text(); }

void TimelineDock::showStatus(const QString& text) { m_status->setText(text); }

void TimelineDock::onSceneChanged() {
    if (m_node != kNoNode && !m_panels.scene()->contains(m_node)) m_node = kNoNode;
    updateRange();
    updateKeys();
}

void TimelineDock::updateRange() {
    // The animation's range, widened to what the user set; the default span when nothing moves.
    const auto range = animationRange(*m_panels.scene());
    if (!range || !(range->second > range->first)) return;
    m_updating = true;
    m_startBox->setValue(std::min(m_startBox->value(), range->first));
    if (m_endBox->value() == kDefaultEnd || m_endBox->value() < range->second) m_endBox->setValue(range->second);
    m_updating = false;
    setTime(m_time);
}

void TimelineDock::updateKeys() {
    m_updating = true;
    const QString chosen = m_property->currentText();
    m_property->clear();
    if (m_node != kNoNode)
        for (const std::string& p : keyableProperties(*m_panels.scene(), m_node)) m_property->addItem(QString::fromStdString(p));
    const int index = m_property->findText(chosen);
    if (index >= 0) m_property->setCurrentIndex(index);
    const bool hasNode = m_node != kNoNode;
    m_property->setEnabled(hasNode);
    m_setKey->setEnabled(hasNode);
    const NodeId track = hasNode ? trackOf(*m_panels.scene(), m_node, property()) : kNoNode;
    m_deleteKey->setEnabled(track != kNoNode);
    m_interpolation->setEnabled(track != kNoNode);
    if (track != kNoNode) {
        const Value* now = m_panels.scene()->node(track).property("interpolation");
        const QString name = now && std::holds_alternative<std::string>(*now) ? QString::fromStdString(std::get<std::string>(*now)) : "linear";
        m_interpolation->setCurrentText(name);
    }
    const auto k = keys();
    if (!hasNode) {
        m_keysLabel->setText(tr("Select a node in the Scene dock to key it."));
    } else if (k.empty()) {
        m_keysLabel->setText(tr("%1 of %2 has no keys.").arg(QString::fromStdString(property()), QString::fromStdString(describeNode(m_panels.scene()->node(m_node)))));
    } else {
        // A captured motion has hundreds of keys: the first few, then how many more (a long line
        // would widen the dock and the window with it).
        constexpr std::size_t kListed = 8;
        QStringList times;
        for (std::size_t i = 0; i < std::min(k.size(), kListed); ++i) times << QString::number(k[i], 'g', 6);
        if (k.size() > kListed) times << tr("… %1").arg(QString::number(k.back(), 'g', 6));
        m_keysLabel->setText(tr("%n key(s) of %1: %2 s", nullptr, static_cast<int>(k.size())).arg(QString::fromStdString(property()), times.join(", ")));
    }
    std::optional<AnimationTrack> shown;
    if (track != kNoNode)
        if (auto read = trackFromNode(*m_panels.scene(), m_panels.scene()->node(track))) shown = std::move(*read);
    m_curves->setTrack(*m_panels.scene(), std::move(shown), startTime(), endTime(), m_time);
    m_updating = false;
}

}  // namespace isolab::app
