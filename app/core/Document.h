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
#include "ViewerState.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/MarchingCubes.h"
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
/// seriesUid picks a DICOM series of a folder (empty: the reader's default, the largest).
/// volumeIndex: which 3-D volume of a 4-D file (fMRI, diffusion, 4-D CT phases); 0 for 3-D files.
Result<LoadedData> loadVolumeData(const std::filesystem::path& path, JobContext* job = nullptr, const std::string& seriesUid = {},
                                  int volumeIndex = 0);

/// The key under which per-dataset settings (window/level) are remembered: the DICOM
/// SeriesInstanceUID when there is one, else the absolute data path.
std::string datasetKey(const LoadedData& data);

/// The GUI's isosurface method: isolab-cli iso's default, so both give the same triangles.
inline constexpr volume::IsoMethod kSurfaceMethod = volume::IsoMethod::MC33;

/// Extracts the isosurface at a level with isolab-cli's default method (MC33, as `isolab-cli iso`),
/// then smooths and decimates it as post asks, with the same library calls and order as the CLI
/// (worker thread safe).
Result<Surface> extractSurface(const volume::Volume& volume, double level, const SurfacePostProcessing& post = {},
                               JobContext* job = nullptr);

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

    /// Replaces the volume; surfaces and measurements are dropped, the crosshair goes to the
    /// volume's centre and the window/level to the data's defaults.
    void setVolume(LoadedData data);

    // Isosurfaces, in display order.
    const std::vector<SurfaceLayer>& surfaces() const { return m_surfaces; }
    const SurfaceLayer* findSurface(int id) const;
    /// Inserts a layer (a new id when layer.id is 0) at index (clamped; -1: the end); returns its id.
    int addSurface(SurfaceLayer layer, int index = -1);
    /// Removes and returns the layer (nullopt when there is no such id), with its former index.
    std::optional<std::pair<SurfaceLayer, int>> removeSurface(int id);
    /// Replaces the layer with the same id; false when there is none.
    bool replaceSurface(const SurfaceLayer& layer);
    /// A fresh id for a layer that is still being extracted (added later with addSurface).
    int reserveSurfaceId() { return m_nextSurfaceId++; }

    const WindowLevel& windowLevel() const { return m_windowLevel; }
    void setWindowLevel(const WindowLevel& wl);

    const std::vector<Measurement>& measurements() const { return m_measurements; }
    int addMeasurement(Measurement m, int index = -1);
    std::optional<std::pair<Measurement, int>> removeMeasurement(int id);

    const Vec3d& crosshairMm() const { return m_crosshairMm; }
    void setCrosshairMm(const Vec3d& p);

signals:
    void volumeChanged();
    void surfacesChanged();
    void windowLevelChanged();
    void measurementsChanged();
    void crosshairChanged();

private:
    std::optional<LoadedData> m_data;
    std::vector<SurfaceLayer> m_surfaces;
    std::vector<Measurement> m_measurements;
    WindowLevel m_windowLevel;
    Vec3d m_crosshairMm;
    int m_nextSurfaceId = 1;
    int m_nextMeasurementId = 1;
};

}  // namespace isolab::app
