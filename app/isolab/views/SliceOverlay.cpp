#include "SliceOverlay.h"

#include <vtkCoordinate.h>
#include <vtkImageActor.h>
#include <vtkImageMapper3D.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "isolab/volume/SliceReslicer.h"

namespace isolab::app {

struct SliceOverlay::Actors {
    vtkNew<vtkImageActor> image;
    vtkNew<vtkTextActor> legend;
    vtkRenderer* renderer = nullptr;
};

namespace {

/// Rainbow ramp (blue, cyan, green, yellow, red) for t in [0, 1].
std::array<unsigned char, 3> rampColour(double t) {
    const auto channel = [](double v) { return static_cast<unsigned char>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); };
    return {channel(1.5 - std::abs(4 * t - 3)), channel(1.5 - std::abs(4 * t - 2)), channel(1.5 - std::abs(4 * t - 1))};
}

}  // namespace

SliceOverlay::SliceOverlay() : m_actors(std::make_unique<Actors>()) {
    auto* property = m_actors->image->GetProperty();
    property->SetColorWindow(255);
    property->SetColorLevel(127.5);
    property->SetInterpolationTypeToLinear();
    m_actors->image->SetPosition(0, 0, 0.5);  // in front of the slice (the camera looks down −z)
    m_actors->image->VisibilityOff();
    m_actors->legend->GetTextProperty()->SetFontSize(13);
    m_actors->legend->GetTextProperty()->SetColor(1.0, 0.75, 0.3);
    m_actors->legend->GetTextProperty()->SetJustificationToRight();
    m_actors->legend->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    m_actors->legend->SetPosition(0.985, 0.06);
    m_actors->legend->VisibilityOff();
}

SliceOverlay::~SliceOverlay() = default;

void SliceOverlay::init(vtkRenderer* renderer) {
    if (m_actors->renderer) return;
    m_actors->renderer = renderer;
    renderer->AddViewProp(m_actors->image);
    renderer->AddViewProp(m_actors->legend);
}

void SliceOverlay::setVolume(const volume::Volume* overlay, double maxValue, const QString& units) {
    if (overlay) m_volume = *overlay;
    else m_volume.reset();
    m_max = maxValue > 0 ? maxValue : 1;
    m_units = units;
    m_sampled.reset();
}

bool SliceOverlay::hasVolume() const { return m_volume.has_value(); }
void SliceOverlay::setVisible(bool visible) { m_visible = visible; }
bool SliceOverlay::isVisible() const { return m_visible; }
void SliceOverlay::setThreshold(double fraction) { m_threshold = std::clamp(fraction, 0.0, 1.0); }
const volume::SliceImage* SliceOverlay::sampled() const { return m_sampled ? &*m_sampled : nullptr; }

double SliceOverlay::valueAt(int x, int y) const {
    if (!m_sampled || x < 0 || y < 0 || x >= m_sampled->width || y >= m_sampled->height) return std::numeric_limits<double>::quiet_NaN();
    return m_sampled->at(x, y);
}

void SliceOverlay::update(const volume::SliceImage* slice) {
    const bool show = slice && m_volume && m_visible && slice->width > 0 && slice->height > 0;
    m_actors->image->SetVisibility(show);
    m_actors->legend->SetVisibility(show);
    if (!show) {
        m_sampled.reset();
        return;
    }
    // The overlay on the slice's own pixels: same origin, directions and pixel size.
    volume::SliceImage sampled = *slice;
    sampled.values.assign(sampled.values.size(), std::numeric_limits<float>::quiet_NaN());
    volume::sampleSlice(*m_volume, sampled);

    const int width = sampled.width, height = sampled.height;
    auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
    colours->SetNumberOfComponents(4);
    colours->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
    unsigned char* out = colours->GetPointer(0);
    const double from = m_threshold * m_max;
    for (int y = 0; y < height; ++y) {
        // VTK's y goes up, the slice's rows go down the screen.
        unsigned char* row = out + 4 * static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width);
        for (int x = 0; x < width; ++x) {
            const double v = sampled.at(x, y);
            unsigned char* px = row + 4 * x;
            if (!(v >= from) || !(m_max > from)) {
                px[0] = px[1] = px[2] = px[3] = 0;
                continue;
            }
            const auto c = rampColour(std::clamp((v - from) / (m_max - from), 0.0, 1.0));
            px[0] = c[0];
            px[1] = c[1];
            px[2] = c[2];
            px[3] = 115;  // a wash: the anatomy stays visible through it
        }
    }
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(width, height, 1);
    image->SetSpacing(sampled.pixelSizeMm, sampled.pixelSizeMm, 1.0);
    image->SetOrigin(0, 0, 0);
    image->GetPointData()->SetScalars(colours);
    m_actors->image->GetMapper()->SetInputData(image);
    m_actors->image->ForceTranslucentOn();
    const QString legend = QStringLiteral("dose wash %1–%2 %3 (%4–100 %)")
                               .arg(from, 0, 'g', 3)
                               .arg(m_max, 0, 'g', 3)
                               .arg(m_units)
                               .arg(std::lround(100 * m_threshold));
    m_actors->legend->SetInput(legend.toUtf8().constData());
    m_sampled = std::move(sampled);
}

}  // namespace isolab::app
