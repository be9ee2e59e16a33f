#pragma once
/// @file Document.h
/// @brief What the application has open: the loaded volume (with its geometry report and display
/// defaults) and the isosurfaces extracted from it. Qt signals, no VTK; views observe it.
///
/// The document changes only on success: a failed load or extraction leaves it as it was.

#include <QObject>
#include <QString>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "DisplayDefaults.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::app {

class JobContext;

/// A volume read from disk, ready to be shown.
struct LoadedData {
    volume::LoadedVolume loaded;
    DisplayDefaults defaults;
    std::filesystem::path path;
    std::vector<std::string> readerWarnings;  ///< warnings of the read besides the geometry report's
};

/// An isosurface of the document's volume.
struct Surface {
    geom::TriangleMesh mesh;
    double level = 0;  ///< volume units
};

/// Reads a volume file or DICOM folder and computes its display defaults (worker thread safe).
/// The error text is the reader's diagnostic (what isolab-cli prints), always naming the path.
Result<LoadedData> loadVolumeData(const std::filesystem::path& path, JobContext* job = nullptr);

/// Extracts the isosurface at a level (worker thread safe).
Result<Surface> extractSurface(const volume::Volume& volume, double level, JobContext* job = nullptr);

class Document : public QObject {
    Q_OBJECT
public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    bool hasVolume() const { return m_data.has_value(); }
    /// The caller checks hasVolume().
    const LoadedData& data() const { return *m_data; }
    const volume::Volume& volume() const { return m_data->loaded.volume; }
    QString displayName() const;

    const Surface* surface() const { return m_surface ? &*m_surface : nullptr; }

    /// Replaces the volume; the old surface is dropped.
    void setVolume(LoadedData data);
    void setSurface(Surface surface);

signals:
    void volumeChanged();
    void surfaceChanged();

private:
    std::optional<LoadedData> m_data;
    std::optional<Surface> m_surface;
};

}  // namespace isolab::app
