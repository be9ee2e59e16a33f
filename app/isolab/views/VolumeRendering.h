#pragma once
/// @file VolumeRendering.h
/// @brief Direct volume rendering in the 3-D view's renderer: vtkSmartVolumeMapper (GPU ray cast;
/// VTK falls back to its CPU ray caster where the GPU path is not supported), its vtkVolume placed
/// on the volume's patient geometry by the prop's user matrix (VtkVolumeAdaptor.h), in the same
/// renderer as the isosurfaces and models so that it is composited with them by depth (the ray
/// caster stops at the opaque geometry's depth buffer). VTK types stay in the .cpp.

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/VolumeRenderingSettings.h"
#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"

class vtkRenderer;
class vtkRenderWindowInteractor;
class vtkVolume;

namespace isolab::app {

/// What the volume rendering is doing, for the window, the tests and the benchmark.
struct VolumeRenderingStatus {
    bool hasVolume = false;           ///< a volume is set (converted for VTK when first shown)
    std::string error;                ///< why the volume set cannot be shown (a failed resampling)
    bool shown = false;               ///< enabled and a volume is set
    std::string mapper;               ///< the mapper vtkSmartVolumeMapper used last: "GPU ray cast", "CPU ray cast", "none yet"
    bool resampled = false;           ///< a gapped series resampled onto a regular grid
    std::string gridDescription;      ///< regularGridPlan's line
    double sampleDistanceMm = 0;      ///< the sample distance set now (larger while interacting)
    bool interacting = false;
    std::array<double, 6> boundsMm{}; ///< LPS bounds of the rendered volume (valid with hasVolume)
};

class VolumeRendering {
public:
    /// Adds its (hidden) prop to @p renderer; follows the camera interaction of @p interactor's
    /// style (StartInteractionEvent / EndInteractionEvent) when given.
    VolumeRendering(vtkRenderer* renderer, vtkRenderWindowInteractor* interactor);
    ~VolumeRendering();
    VolumeRendering(const VolumeRendering&) = delete;
    VolumeRendering& operator=(const VolumeRendering&) = delete;

    /// The voxels to render (shared, never copied unless a gapped series must be resampled, which
    /// happens when the rendering is first enabled); null removes them. Fails (nothing shown) when
    /// the resampling fails (now, or later: status().error).
    Status setVolume(std::shared_ptr<const volume::Volume> volume);
    void setSettings(const VolumeRenderingSettings& settings);
    const VolumeRenderingSettings& settings() const;
    /// Interactive quality: while @p on (the camera moves) the sample distance is the settings'
    /// times interactiveFactor; off restores full quality. Nothing when interactiveQuality is off.
    void setInteracting(bool on);
    VolumeRenderingStatus status() const;

    /// Called with the crop box's LPS bounds while its handles are dragged (@p final false) and on
    /// release (true).
    using CropEdited = std::function<void(const std::array<double, 6>& boundsMm, bool final)>;
    /// The crop box's handles in the 3-D view (a vtkBoxWidget2 without rotation, so the box stays
    /// the axis-aligned LPS box the settings hold): shown while @p on, the rendering is shown and
    /// cropping is on, placed at the settings' crop box whenever they change (not while dragged).
    /// Nothing without an interactor.
    void setCropHandles(bool on, CropEdited edited);
    /// Whether the handles are shown now.
    bool cropHandlesShown() const;
    /// The box the handles show (LPS mm bounds).
    std::array<double, 6> cropHandlesBounds() const;
    vtkVolume* prop() const;

private:
    void apply();
    void placeCropHandles();
    struct Pipeline;
    std::unique_ptr<Pipeline> m_pipeline;
};

}  // namespace isolab::app
