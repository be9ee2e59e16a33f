#pragma once
/// @file SliceOverlay.h
/// @brief A second volume (an RT dose) drawn over a slice view as a colour wash: resampled on the
/// slice's own pixel grid (volume::sampleSlice, exact patient geometry of both volumes), coloured
/// by a rainbow ramp from a threshold to the maximum, transparent below the threshold.

#include <QString>

#include <memory>
#include <optional>

#include "isolab/volume/SliceImage.h"
#include "isolab/volume/Volume.h"

class vtkRenderer;

namespace isolab::app {

class SliceOverlay {
public:
    SliceOverlay();
    ~SliceOverlay();
    SliceOverlay(const SliceOverlay&) = delete;
    SliceOverlay& operator=(const SliceOverlay&) = delete;

    /// Adds the overlay's actors to the view's renderer (once).
    void init(vtkRenderer* renderer);
    /// The volume to wash over the slices (copied: voxels are shared); nullptr removes it.
    /// maxValue is the top of the colour ramp (the dose maximum), units its unit ("Gy").
    void setVolume(const volume::Volume* overlay, double maxValue, const QString& units);
    bool hasVolume() const;
    void setVisible(bool visible);
    bool isVisible() const;
    /// Fraction of maxValue below which the wash is transparent (default 0.1: the 10 % isodose).
    void setThreshold(double fraction);
    /// Resamples the overlay on the slice's grid and redraws; nullptr hides it.
    void update(const volume::SliceImage* slice);
    /// The overlay's value at a slice pixel of the last update (NaN outside the overlay or none).
    double valueAt(int x, int y) const;
    /// The last resampled overlay (null when none).
    const volume::SliceImage* sampled() const;

private:
    struct Actors;
    std::unique_ptr<Actors> m_actors;
    std::optional<volume::Volume> m_volume;
    std::optional<volume::SliceImage> m_sampled;
    double m_max = 1, m_threshold = 0.1;
    QString m_units;
    bool m_visible = true;
};

}  // namespace isolab::app
