#include "isolab/plugin/ui/ParameterForm.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>

#include <array>
#include <cmath>
#include <optional>
#include <limits>

#include "isolab/plugin/SceneQuery.h"

namespace isolab::plugin {

namespace {

QString specToolTip(const ParameterSpec& spec) {
    QString tip = QString::fromStdString(spec.help);
    const std::string constraints = describeConstraints(spec);
    if (!constraints.empty()) tip += (tip.isEmpty() ? "" : "\n") + QString::fromStdString(constraints);
    if (!spec.units.empty()) tip += (tip.isEmpty() ? "" : "\n") + QString::fromStdString("units: " + spec.units);
    return tip;
}

QDoubleSpinBox* doubleSpin(const ParameterSpec& spec, QWidget* parent) {
    auto* box = new QDoubleSpinBox(parent);
    box->setDecimals(6);
    const double big = 1e12;
    // An exclusive bound is nudged inwards so the box cannot hold the excluded value.
    double lo = spec.minimum.value_or(-big), hi = spec.maximum.value_or(big);
    if (spec.minimum && spec.exclusiveMinimum) lo = std::nextafter(lo, hi) + 1e-6;
    if (spec.maximum && spec.exclusiveMaximum) hi = std::nextafter(hi, lo) - 1e-6;
    box->setRange(lo, hi);
    if (!spec.units.empty()) box->setSuffix(QString::fromStdString(" " + spec.units));
    return box;
}

/// A combo box that asks to be refilled just before it opens (the document may have changed).
class NodePicker : public QComboBox {
public:
    using QComboBox::QComboBox;
    std::function<void()> beforePopup;
    void showPopup() override {
        if (beforePopup) beforePopup();
        QComboBox::showPopup();
    }
};

constexpr qulonglong kNoNodeData = 0;  // kNoNode: the "(none)" entry

/// Refills @p picker with the nodes of @p scene that @p spec accepts, keeping its selection (a
/// node no longer there stays listed as such, so a value is never changed behind the user's back).
void fillNodePicker(QComboBox* picker, const ParameterSpec& spec, const Scene* scene) {
    const qulonglong current = picker->currentIndex() < 0 ? kNoNodeData : picker->currentData().toULongLong();
    const QSignalBlocker block(picker);
    picker->clear();
    if (!spec.required()) picker->addItem(QObject::tr("(none)"), kNoNodeData);
    if (scene)
        for (const NodeId id : scene->nodeIds()) {
            const Node& node = scene->node(id);
            if (spec.nodeType.empty() || node.type == spec.nodeType)
                picker->addItem(QString::fromStdString(describeNode(node)), qulonglong{id});
        }
    int index = picker->findData(current);
    if (index < 0 && current != kNoNodeData) {
        picker->addItem(QObject::tr("node %1 (not in the document)").arg(current), current);
        index = picker->count() - 1;
    }
    picker->setCurrentIndex(index < 0 && picker->count() > 0 ? 0 : index);
}

/// Where the form's node pickers find the document, and how to refresh them: a child object, not
/// members, because ParameterForm's layout is part of the plugin SDK's ABI (plugins built against
/// an older header allocate it).
class SceneSource : public QObject {
public:
    using QObject::QObject;
    std::function<const Scene*()> scene;
    std::vector<std::function<void()>> refreshers;
};

SceneSource* sceneSourceOf(const QObject* form) {
    for (QObject* child : form->children())
        if (auto* source = dynamic_cast<SceneSource*>(child)) return source;
    return nullptr;
}

}  // namespace

ParameterForm::ParameterForm(std::vector<ParameterSpec> specs, QWidget* parent) : QWidget(parent), m_specs(std::move(specs)) {
    auto* layout = new QFormLayout(this);
    auto* source = new SceneSource(this);
    for (const auto& spec : m_specs) {
        QWidget* editor = nullptr;
        const std::string name = spec.name;
        switch (spec.type) {
            case ParameterType::Bool: {
                auto* box = new QCheckBox(this);
                connect(box, &QCheckBox::toggled, this, &ParameterForm::changed);
                m_readers[name] = [box] { return std::optional<Value>(box->isChecked()); };
                m_writers[name] = [box](const Value& v) { if (auto b = std::get_if<bool>(&v)) box->setChecked(*b); };
                editor = box;
                break;
            }
            case ParameterType::Int: {
                auto* box = new QSpinBox(this);
                const double lo = spec.minimum.value_or(std::numeric_limits<int>::min());
                const double hi = spec.maximum.value_or(std::numeric_limits<int>::max());
                box->setRange(static_cast<int>(std::max<double>(lo + (spec.exclusiveMinimum ? 1 : 0), std::numeric_limits<int>::min())),
                              static_cast<int>(std::min<double>(hi - (spec.exclusiveMaximum ? 1 : 0), std::numeric_limits<int>::max())));
                if (!spec.units.empty()) box->setSuffix(QString::fromStdString(" " + spec.units));
                connect(box, qOverload<int>(&QSpinBox::valueChanged), this, &ParameterForm::changed);
                m_readers[name] = [box] { return std::optional<Value>(std::int64_t{box->value()}); };
                m_writers[name] = [box](const Value& v) { if (auto i = std::get_if<std::int64_t>(&v)) box->setValue(static_cast<int>(*i)); };
                editor = box;
                break;
            }
            case ParameterType::Double: {
                auto* box = doubleSpin(spec, this);
                connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &ParameterForm::changed);
                m_readers[name] = [box] { return std::optional<Value>(box->value()); };
                m_writers[name] = [box](const Value& v) {
                    if (auto d = std::get_if<double>(&v)) box->setValue(*d);
                    else if (auto i = std::get_if<std::int64_t>(&v)) box->setValue(static_cast<double>(*i));
                };
                editor = box;
                break;
            }
            case ParameterType::Enum: {
                auto* box = new QComboBox(this);
                for (const auto& c : spec.choices) box->addItem(QString::fromStdString(c));
                connect(box, qOverload<int>(&QComboBox::currentIndexChanged), this, &ParameterForm::changed);
                m_readers[name] = [box] { return std::optional<Value>(box->currentText().toStdString()); };
                m_writers[name] = [box](const Value& v) {
                    if (auto s = std::get_if<std::string>(&v)) box->setCurrentText(QString::fromStdString(*s));
                };
                editor = box;
                break;
            }
            case ParameterType::Path: {
                auto* row = new QWidget(this);
                auto* h = new QHBoxLayout(row);
                h->setContentsMargins(0, 0, 0, 0);
                auto* line = new QLineEdit(row);
                line->setObjectName(QString::fromStdString(name));
                auto* browse = new QPushButton(tr("Browse..."), row);
                h->addWidget(line, 1);
                h->addWidget(browse);
                QString filter;
                for (const auto& e : spec.extensions) filter += (filter.isEmpty() ? "" : " ") + QString::fromStdString("*" + e);
                const PathRole role = spec.pathRole;
                connect(browse, &QPushButton::clicked, this, [this, line, filter, role] {
                    const QString f = filter.isEmpty() ? QString() : tr("Files (%1)").arg(filter);
                    const QString chosen = role == PathRole::Output ? QFileDialog::getSaveFileName(this, QString(), line->text(), f)
                                           : role == PathRole::Folder ? QFileDialog::getExistingDirectory(this, QString(), line->text())
                                                                      : QFileDialog::getOpenFileName(this, QString(), line->text(), f);
                    if (!chosen.isEmpty()) line->setText(chosen);
                });
                connect(line, &QLineEdit::textChanged, this, &ParameterForm::changed);
                m_readers[name] = [line] {
                    return line->text().isEmpty() ? std::nullopt : std::optional<Value>(line->text().toStdString());
                };
                m_writers[name] = [line](const Value& v) { if (auto s = std::get_if<std::string>(&v)) line->setText(QString::fromStdString(*s)); };
                m_editors[name] = line;
                editor = row;
                break;
            }
            case ParameterType::Vector3: {
                auto* row = new QWidget(this);
                auto* h = new QHBoxLayout(row);
                h->setContentsMargins(0, 0, 0, 0);
                std::array<QDoubleSpinBox*, 3> boxes{};
                for (auto& b : boxes) {
                    b = doubleSpin(spec, row);
                    h->addWidget(b);
                    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &ParameterForm::changed);
                }
                m_readers[name] = [boxes] { return std::optional<Value>(Vec3{boxes[0]->value(), boxes[1]->value(), boxes[2]->value()}); };
                m_writers[name] = [boxes](const Value& v) {
                    if (auto p = std::get_if<Vec3>(&v))
                        for (int i = 0; i < 3; ++i) boxes[static_cast<std::size_t>(i)]->setValue((*p)[static_cast<std::size_t>(i)]);
                };
                editor = row;
                break;
            }
            case ParameterType::NodeRef: {
                auto* picker = new NodePicker(this);
                const ParameterSpec copy = spec;
                const auto refresh = [source, picker, copy] { fillNodePicker(picker, copy, source->scene ? source->scene() : nullptr); };
                picker->beforePopup = refresh;
                source->refreshers.push_back(refresh);
                refresh();
                connect(picker, qOverload<int>(&QComboBox::currentIndexChanged), this, &ParameterForm::changed);
                m_readers[name] = [picker]() -> std::optional<Value> {
                    const qulonglong id = picker->currentIndex() < 0 ? kNoNodeData : picker->currentData().toULongLong();
                    if (id == kNoNodeData) return std::nullopt;
                    return Value(NodeRef{NodeId{id}});
                };
                m_writers[name] = [picker, refresh](const Value& v) {
                    const auto* ref = std::get_if<NodeRef>(&v);
                    const auto* whole = std::get_if<std::int64_t>(&v);
                    const qulonglong id = ref ? qulonglong{ref->id} : whole && *whole > 0 ? static_cast<qulonglong>(*whole) : kNoNodeData;
                    if (picker->findData(id) < 0 && id != kNoNodeData) {
                        picker->addItem(tr("node %1").arg(id), id);
                        picker->setCurrentIndex(picker->count() - 1);
                        refresh();  // names it when the document has it
                    }
                    picker->setCurrentIndex(picker->findData(id));
                };
                editor = picker;
                break;
            }
            case ParameterType::String:
            case ParameterType::DoubleList: {
                // Text forms as on the command line ("1,2,3" for lists).
                auto* line = new QLineEdit(this);
                connect(line, &QLineEdit::textChanged, this, &ParameterForm::changed);
                const ParameterSpec copy = spec;
                m_readers[name] = [line, copy]() -> std::optional<Value> {
                    // Empty is "not given", except for text whose table gives a default (then "" is a value).
                    if (line->text().isEmpty() && (copy.type != ParameterType::String || !copy.defaultValue)) return std::nullopt;
                    auto parsed = parseParameterValue(copy, line->text().toStdString());
                    // An unparsable entry is passed on as text, so validation names the parameter.
                    return parsed ? *parsed : Value(line->text().toStdString());
                };
                m_writers[name] = [line](const Value& v) {
                    line->setText(QString::fromStdString(formatValue(v)));
                };
                editor = line;
                break;
            }
        }
        editor->setToolTip(specToolTip(spec));
        if (!m_editors.count(name)) {
            editor->setObjectName(QString::fromStdString(name));
            m_editors[name] = editor;
        }
        if (spec.defaultValue) m_writers[name](*spec.defaultValue);
        layout->addRow(QString::fromStdString(spec.displayLabel()), editor);
    }
}

ParameterValues ParameterForm::values() const {
    ParameterValues out;
    for (const auto& [name, read] : m_readers)
        if (auto v = read()) out.set(name, std::move(*v));
    return out;
}

void ParameterForm::setValues(const ParameterValues& values) {
    for (const auto& [name, value] : values.all())
        if (auto it = m_writers.find(name); it != m_writers.end()) it->second(value);
}

void ParameterForm::setScene(std::function<const Scene*()> scene) {
    SceneSource* source = sceneSourceOf(this);
    source->scene = std::move(scene);
    for (const auto& refresh : source->refreshers) refresh();
}

QWidget* ParameterForm::editor(const std::string& name) const {
    auto it = m_editors.find(name);
    return it == m_editors.end() ? nullptr : it->second;
}

}  // namespace isolab::plugin
