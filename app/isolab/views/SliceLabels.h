#pragma once
/// @file SliceLabels.h
/// @brief A label map drawn over a slice view: each pixel takes the label of the nearest voxel (the
/// label map's own exact geometry), filled in its segment's colour at the given opacity with its
/// outline opaque, so segments read on any anatomy. Hidden segments and background are transparent.

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "isolab/volume/Segmentation.h"
#include "isolab/volume/SliceImage.h"

class vtkRenderer;

namespace isolab::app {

struct LabelColour {
    volume::Label label = 1;
    std::array<double, 3> colour{1, 0, 0};  ///< display sRGB in [0, 1]
};

class SliceLabels {
public:
    SliceLabels();
    ~SliceLabels();
    SliceLabels(const SliceLabels&) = delete;
    SliceLabels& operator=(const SliceLabels&) = delete;

    void init(vtkRenderer* renderer);
    /// The label map (copied: voxels shared) and the colours of the segments shown; nullptr removes it.
    void setLabels(const volume::Volume* labels, const std::vector<LabelColour>& colours, double opacity);
    bool hasLabels() const { return m_labels.has_value(); }
    /// Samples the labels on the slice's pixels and redraws; nullptr hides them.
    void update(const volume::SliceImage* slice);
    /// The label at a slice pixel of the last update (0: background, outside or none).
    volume::Label labelAt(int x, int y) const;
    /// Pixels of the last update that show a segment.
    int64_t labelledPixels() const { return m_labelled; }

private:
    struct Actors;
    std::unique_ptr<Actors> m_actors;
    std::optional<volume::Volume> m_labels;
    std::vector<std::array<unsigned char, 4>> m_table;  ///< by label; alpha 0 for hidden ones
    double m_opacity = 0.5;
    int m_width = 0, m_height = 0;
    std::vector<volume::Label> m_sampled;
    int64_t m_labelled = 0;
};

}  // namespace isolab::app
