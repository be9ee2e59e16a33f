#include "SliceLabels.h"

#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

namespace isolab::app {

struct SliceLabels::Actors {
    vtkNew<vtkImageActor> image;
    vtkRenderer* renderer = nullptr;
};

SliceLabels::SliceLabels() : m_actors(std::make_unique<Actors>()) {
    auto* property = m_actors->image->GetProperty();
    property->SetColorWindow(255);
    property->SetColorLevel(127.5);
    property->SetInterpolationTypeToNearest();  // labels are not blended between pixels
    m_actors->image->SetPosition(0, 0, 0.4);     // in front of the slice, behind a dose wash
    m_actors->image->VisibilityOff();
    m_actors->image->PickableOff();
}

SliceLabels::~SliceLabels() = default;

void SliceLabels::init(vtkRenderer* renderer) {
    if (m_actors->renderer) return;
    m_actors->renderer = renderer;
    renderer->AddViewProp(m_actors->image);
}

void SliceLabels::setLabels(const volume::Volume* labels, const std::vector<LabelColour>& colours, double opacity) {
    if (labels && labels->scalarType() == volume::ScalarType::UInt16) m_labels = *labels;
    else m_labels.reset();
    m_opacity = std::clamp(opacity, 0.0, 1.0);
    volume::Label top = 0;
    for (const auto& c : colours) top = std::max(top, c.label);
    m_table.assign(static_cast<std::size_t>(top) + 1, {0, 0, 0, 0});
    for (const auto& c : colours) {
        auto& entry = m_table[c.label];
        for (int i = 0; i < 3; ++i) entry[static_cast<std::size_t>(i)] = static_cast<unsigned char>(std::lround(255 * std::clamp(c.colour[static_cast<std::size_t>(i)], 0.0, 1.0)));
        entry[3] = 255;
    }
}

volume::Label SliceLabels::labelAt(int x, int y) const {
    if (x < 0 || y < 0 || x >= m_width || y >= m_height || m_sampled.empty()) return 0;
    return m_sampled[static_cast<std::size_t>(y) * static_cast<std::size_t>(m_width) + static_cast<std::size_t>(x)];
}

void SliceLabels::update(const volume::SliceImage* slice) {
    const bool show = slice && m_labels && slice->width > 0 && slice->height > 0;
    m_actors->image->SetVisibility(show);
    m_labelled = 0;
    if (!show) {
        m_sampled.clear();
        m_width = m_height = 0;
        return;
    }
    const int width = slice->width, height = slice->height;
    m_width = width;
    m_height = height;
    m_sampled.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
    const auto& d = m_labels->dims();
    const volume::Label* v = m_labels->dataAs<volume::Label>();
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            geom::Vec3d voxel;
            if (!volume::voxelFromPatient(*m_labels, slice->patientAt(x, y), voxel)) continue;
            const int64_t i = std::llround(voxel.x), j = std::llround(voxel.y), k = std::llround(voxel.z);
            if (i < 0 || j < 0 || k < 0 || i >= d[0] || j >= d[1] || k >= d[2]) continue;
            m_sampled[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] = v[m_labels->index(i, j, k)];
        }
    }
    auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
    colours->SetNumberOfComponents(4);
    colours->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
    unsigned char* out = colours->GetPointer(0);
    const auto fill = static_cast<unsigned char>(std::lround(255 * m_opacity));
    for (int y = 0; y < height; ++y) {
        unsigned char* row = out + 4 * static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width);  // VTK's y goes up
        for (int x = 0; x < width; ++x) {
            const volume::Label l = labelAt(x, y);
            unsigned char* px = row + 4 * x;
            const bool shown = l != 0 && l < m_table.size() && m_table[l][3] != 0;
            if (!shown) {
                px[0] = px[1] = px[2] = px[3] = 0;
                continue;
            }
            ++m_labelled;
            const auto& c = m_table[l];
            px[0] = c[0];
            px[1] = c[1];
            px[2] = c[2];
            // The outline (a 4-neighbour of another label) opaque, the inside a wash.
            const bool edge = labelAt(x - 1, y) != l || labelAt(x + 1, y) != l || labelAt(x, y - 1) != l || labelAt(x, y + 1) != l;
            px[3] = edge ? 255 : fill;
        }
    }
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(width, height, 1);
    image->SetSpacing(slice->pixelSizeMm, slice->pixelSizeMm, 1.0);
    image->SetOrigin(0, 0, 0);
    image->GetPointData()->SetScalars(colours);
    m_actors->image->GetMapper()->SetInputData(image);
    m_actors->image->ForceTranslucentOn();
}

}  // namespace isolab::app
