#include "Document.h"

#include "BackgroundJob.h"
#include "isolab/volume/MarchingCubes.h"

namespace isolab::app {

Result<LoadedData> loadVolumeData(const std::filesystem::path& path, JobContext* job) {
    volume::ReadOptions options;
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

Result<Surface> extractSurface(const volume::Volume& volume, double level, JobContext* job) {
    volume::IsoOptions options;
    options.level = level;
    options.normals = true;
    if (job) options.progress = [job](double fraction) { return job->progress(fraction, "isosurface"); };
    auto mesh = volume::marchingCubes(volume, options);
    if (!mesh) return Result<Surface>::failureFrom(mesh);
    return Surface{std::move(*mesh), level};
}

Document::Document(QObject* parent) : QObject(parent) {}
Document::~Document() = default;

QString Document::displayName() const {
    if (!m_data) return {};
    return QString::fromStdString(m_data->path.filename().string());
}

void Document::setVolume(LoadedData data) {
    m_data = std::move(data);
    m_surface.reset();
    emit volumeChanged();
    emit surfaceChanged();
}

void Document::setSurface(Surface surface) {
    m_surface = std::move(surface);
    emit surfaceChanged();
}

}  // namespace isolab::app
