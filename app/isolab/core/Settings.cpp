#include "Settings.h"

#include <QCryptographicHash>
#include <QSettings>

namespace isolab::app {

namespace {

/// QSettings keys may not hold '/' or arbitrary characters: a hash of the dataset key.
QString windowLevelKey(const std::string& datasetKey) {
    const QByteArray hash = QCryptographicHash::hash(QByteArray::fromStdString(datasetKey), QCryptographicHash::Sha1).toHex();
    return QStringLiteral("windowLevel/") + QString::fromLatin1(hash);
}

}  // namespace

std::optional<WindowLevel> rememberedWindowLevel(const std::string& datasetKey) {
    QSettings settings;
    const QString key = windowLevelKey(datasetKey);
    if (!settings.contains(key + "/window")) return std::nullopt;
    bool okW = false, okL = false;
    const WindowLevel wl{settings.value(key + "/window").toDouble(&okW), settings.value(key + "/level").toDouble(&okL)};
    if (!okW || !okL || !(wl.window > 0)) return std::nullopt;
    return wl;
}

void rememberWindowLevel(const std::string& datasetKey, const WindowLevel& wl) {
    QSettings settings;
    const QString key = windowLevelKey(datasetKey);
    settings.setValue(key + "/window", wl.window);
    settings.setValue(key + "/level", wl.level);
}

bool hidePatientDetails() { return QSettings().value(QStringLiteral("privacy/hidePatientDetails"), false).toBool(); }

void setHidePatientDetails(bool hide) { QSettings().setValue(QStringLiteral("privacy/hidePatientDetails"), hide); }

uint64_t rememberedMemoryBudget() {
    bool ok = false;
    const qulonglong bytes = QSettings().value(QStringLiteral("memory/budgetBytes"), 0).toULongLong(&ok);
    return ok ? bytes : 0;
}

void rememberMemoryBudget(uint64_t bytes) { QSettings().setValue(QStringLiteral("memory/budgetBytes"), static_cast<qulonglong>(bytes)); }

QStringList recentFiles() { return QSettings().value(QStringLiteral("recentFiles")).toStringList(); }

void addRecentFile(const QString& path) {
    QStringList list = recentFiles();
    list.removeAll(path);
    list.prepend(path);
    while (list.size() > kMaxRecentFiles) list.removeLast();
    QSettings().setValue(QStringLiteral("recentFiles"), list);
}

}  // namespace isolab::app
