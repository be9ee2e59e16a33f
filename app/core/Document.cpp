#include "Document.h"

#include "BackgroundJob.h"
#include "isolab/geom/MeshPostProcess.h"
#include "isolab/volume/MarchingCubes.h"

#include <algorithm>

namespace isolab::app {

Result<LoadedData> loadVolumeData(const std::filesystem::path& path, JobContext* job, const std::string& seriesUid, int volumeIndex) {
    volume::ReadOptions options;
    options.seriesUid = seriesUid;
    options.volumeIndex = std::max(volumeIndex, 0);  // a 4-D file opens at its first volume
    if (job) options.progress = [job](double fraction, const char* stage) { return job->progress(fraction, stage); };
    auto loaded = volume::readVolume(path, options);
    if (!loaded) {
        // The reader names the file; make sure of it, since the user sees only this line.
        auto diagnostics = loaded.diagnostics();
        const std::string text = loaded.errorText();
        if (text.find(path.filename().string()) == std::string::npos) {
            for (auto& d : diagnostics)
                if (d.location.empty()) d.location = path.string();
        }
        if (diagnostics.empty()) diagnostics.push_back({Severity::Error, "cannot be read", path.string()});
        return Result<LoadedData>::failure(std::move(diagnostics));
    }
    if (job && job->cancelled()) return Result<LoadedData>::failure("cancelled", path.string());

    LoadedData data;
    data.path = path;
    data.loaded = std::move(*loaded);
    if (job) job->progress(1.0, "intensity statistics");
    data.defaults = displayDefaults(data.loaded.volume);
    std::vector<Diagnostic> warnings;
    for (const auto& d : loaded.diagnostics()) {
        if (d.severity != Severity::Warning) continue;
        warnings.push_back(d);
        data.readerWarnings.push_back(d.text());
    }
    return Result<LoadedData>(std::move(data), std::move(warnings));
}

Result<Surface> extractSurface(const volume::Volume& volume, double level, const SurfacePostProcessing& post, JobContext* job) {
    volume::IsoPipelineOptions options;
    options.iso.level = level;
    options.iso.method = kSurfaceMethod;
    options.iso.normals = true;
    options.post = post;
    if (job) options.progress = [job](double fraction, const char* stage) { return job->progress(fraction, stage); };
    auto done = volume::isosurfacePipeline(volume, options);
    if (!done) return Result<Surface>::failureFrom(done);
    return Surface{std::move(done->mesh), level};
}

std::string datasetKey(const LoadedData& data) {
    const auto& metadata = data.loaded.volume.metadata;
    if (const auto it = metadata.find("SeriesInstanceUID"); it != metadata.end() && !it->second.empty()) return "uid:" + it->second;
    if (!data.loaded.selectedSeries.empty()) return "uid:" + data.loaded.selectedSeries;
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(data.path, ec);
    return "path:" + (ec ? data.path : absolute).lexically_normal().string();
}

Document::Document(QObject* parent) : QObject(parent) {}
Document::~Document() = default;

QString Document::displayName() const {
    if (!m_data) return {};
    return QString::fromStdString(m_data->path.filename().string());
}

void Document::setVolume(LoadedData data) {
    m_data = std::move(data);
    m_surfaces.clear();
    m_measurements.clear();
    const auto& v = m_data->loaded.volume;
    const auto& d = v.dims();
    m_crosshairMm = v.geometry.patientFromVoxel(0.5 * double(d[0] - 1), 0.5 * double(d[1] - 1), 0.5 * double(d[2] - 1));
    m_windowLevel = {m_data->defaults.window, m_data->defaults.level};
    emit volumeChanged();
    emit surfacesChanged();
    emit measurementsChanged();
    emit windowLevelChanged();
    emit crosshairChanged();
}

const SurfaceLayer* Document::findSurface(int id) const {
    for (const auto& s : m_surfaces)
        if (s.id == id) return &s;
    return nullptr;
}

int Document::addSurface(SurfaceLayer layer, int index) {
    if (layer.id <= 0) layer.id = m_nextSurfaceId;
    m_nextSurfaceId = std::max(m_nextSurfaceId, layer.id + 1);
    const int id = layer.id;
    const auto size = static_cast<int>(m_surfaces.size());
    const int at = index < 0 || index > size ? size : index;
    m_surfaces.insert(m_surfaces.begin() + at, std::move(layer));
    emit surfacesChanged();
    return id;
}

std::optional<std::pair<SurfaceLayer, int>> Document::removeSurface(int id) {
    for (std::size_t i = 0; i < m_surfaces.size(); ++i) {
        if (m_surfaces[i].id != id) continue;
        auto layer = std::move(m_surfaces[i]);
        m_surfaces.erase(m_surfaces.begin() + static_cast<std::ptrdiff_t>(i));
        emit surfacesChanged();
        return std::make_pair(std::move(layer), static_cast<int>(i));
    }
    return std::nullopt;
}

bool Document::replaceSurface(const SurfaceLayer& layer) {
    for (auto& s : m_surfaces) {
        if (s.id != layer.id) continue;
        s = layer;
        emit surfacesChanged();
        return true;
    }
    return false;
}

void Document::setWindowLevel(const WindowLevel& wl) {
    if (wl == m_windowLevel) return;
    m_windowLevel = wl;
    emit windowLevelChanged();
}

int Document::addMeasurement(Measurement m, int index) {
    if (m.id <= 0) m.id = m_nextMeasurementId;
    m_nextMeasurementId = std::max(m_nextMeasurementId, m.id + 1);
    const int id = m.id;
    const auto size = static_cast<int>(m_measurements.size());
    const int at = index < 0 || index > size ? size : index;
    m_measurements.insert(m_measurements.begin() + at, std::move(m));
    emit measurementsChanged();
    return id;
}

std::optional<std::pair<Measurement, int>> Document::removeMeasurement(int id) {
    for (std::size_t i = 0; i < m_measurements.size(); ++i) {
        if (m_measurements[i].id != id) continue;
        auto m = std::move(m_measurements[i]);
        m_measurements.erase(m_measurements.begin() + static_cast<std::ptrdiff_t>(i));
        emit measurementsChanged();
        return std::make_pair(std::move(m), static_cast<int>(i));
    }
    return std::nullopt;
}

void Document::setCrosshairMm(const Vec3d& p) {
    if (p == m_crosshairMm) return;
    m_crosshairMm = p;
    emit crosshairChanged();
}

}  // namespace isolab::app
