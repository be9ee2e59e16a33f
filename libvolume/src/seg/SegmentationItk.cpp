// The segmentation tools that ITK does well (Segmentation.h): region growing, connected
// components, binary morphology and the signed distance maps of shape-based slice interpolation.
// ITK images wrap Isolab's voxel buffers without copying (spacing 1: these filters work on the
// index grid; millimetre radii and distances are converted here).
#include <itkBinaryBallStructuringElement.h>
#include <itkBinaryMorphologicalClosingImageFilter.h>
#include <itkBinaryMorphologicalOpeningImageFilter.h>
#include <itkConfidenceConnectedImageFilter.h>
#include <itkConnectedComponentImageFilter.h>
#include <itkConnectedThresholdImageFilter.h>
#include <itkImage.h>
#include <itkSignedMaurerDistanceMapImageFilter.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "isolab/volume/Segmentation.h"

namespace isolab::volume {

namespace {

template <class T> using Image3 = itk::Image<T, 3>;
using Mask3 = Image3<uint8_t>;

/// An ITK image over @p data (not owned, not copied).
template <class T>
typename Image3<T>::Pointer wrap(const T* data, const Dims& d) {
    auto image = Image3<T>::New();
    typename Image3<T>::RegionType region;
    region.SetSize({{static_cast<itk::SizeValueType>(d[0]), static_cast<itk::SizeValueType>(d[1]), static_cast<itk::SizeValueType>(d[2])}});
    image->SetRegions(region);
    image->GetPixelContainer()->SetImportPointer(const_cast<T*>(data), static_cast<itk::SizeValueType>(d[0] * d[1] * d[2]), false);
    return image;
}

/// A 0/1 mask of one label, in its own buffer.
Mask3::Pointer maskOf(const Volume& labels, Label label) {
    const auto& d = labels.dims();
    auto mask = Mask3::New();
    Mask3::RegionType region;
    region.SetSize({{static_cast<itk::SizeValueType>(d[0]), static_cast<itk::SizeValueType>(d[1]), static_cast<itk::SizeValueType>(d[2])}});
    mask->SetRegions(region);
    mask->Allocate();
    const Label* v = labels.dataAs<Label>();
    uint8_t* m = mask->GetBufferPointer();
    const int64_t n = labels.voxelCount();
    for (int64_t i = 0; i < n; ++i) m[i] = v[i] == label ? 1 : 0;
    return mask;
}

/// Writes @p label where the mask is set (under the overwrite rule); the count changed.
int64_t applyMask(const uint8_t* mask, Volume& labels, Label label, Overwrite overwrite) {
    Label* v = labels.dataAs<Label>();
    const int64_t n = labels.voxelCount();
    int64_t changed = 0;
    for (int64_t i = 0; i < n; ++i) {
        if (!mask[i] || v[i] == label || (overwrite == Overwrite::Background && v[i] != 0)) continue;
        v[i] = label;
        ++changed;
    }
    return changed;
}

std::string describe(const itk::ExceptionObject& e) {
    std::string text = e.GetDescription();
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    return text;
}

Status checkSeeds(const Volume& image, const std::vector<Voxel>& seeds) {
    if (seeds.empty()) return Status::failure("region growing needs at least one seed");
    const auto& d = image.dims();
    for (const auto& s : seeds) {
        for (int a = 0; a < 3; ++a) {
            if (s[a] < 0 || s[a] >= d[a])
                return Status::failure("seed (" + std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " + std::to_string(s[2]) +
                                       ") is outside the volume's " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
                                       std::to_string(d[2]) + " voxels");
        }
    }
    return Ok{};
}

itk::Index<3> itkIndex(const Voxel& v) { return {{v[0], v[1], v[2]}}; }

/// [lower, upper] as the pixel type's values (integers: rounded inwards and clamped).
template <class T>
std::pair<T, T> interval(double lower, double upper) {
    if constexpr (std::is_integral_v<T>) {
        const double lo = std::clamp(std::ceil(lower), double(std::numeric_limits<T>::lowest()), double(std::numeric_limits<T>::max()));
        const double hi = std::clamp(std::floor(upper), double(std::numeric_limits<T>::lowest()), double(std::numeric_limits<T>::max()));
        return {static_cast<T>(lo), static_cast<T>(hi)};
    } else {
        return {static_cast<T>(lower), static_cast<T>(upper)};
    }
}

/// The labels of the face-connected islands of one label (0 elsewhere) and their voxel counts
/// (index = island label).
std::pair<Image3<uint32_t>::Pointer, std::vector<int64_t>> islands(const Volume& labels, Label label) {
    auto mask = maskOf(labels, label);
    auto components = itk::ConnectedComponentImageFilter<Mask3, Image3<uint32_t>>::New();
    components->SetInput(mask);
    components->SetFullyConnected(false);
    components->Update();
    Image3<uint32_t>::Pointer out = components->GetOutput();
    std::vector<int64_t> sizes(static_cast<std::size_t>(components->GetObjectCount()) + 1, 0);
    const uint32_t* c = out->GetBufferPointer();
    const int64_t n = labels.voxelCount();
    for (int64_t i = 0; i < n; ++i) ++sizes[c[i]];
    sizes[0] = 0;
    return {out, sizes};
}

int64_t clearIslands(Volume& labels, const uint32_t* components, const std::vector<char>& clear) {
    Label* v = labels.dataAs<Label>();
    const int64_t n = labels.voxelCount();
    int64_t cleared = 0;
    for (int64_t i = 0; i < n; ++i) {
        if (components[i] && clear[components[i]]) {
            v[i] = 0;
            ++cleared;
        }
    }
    return cleared;
}

/// An ellipsoidal ball of radiusMm in voxels along each axis (at least one).
itk::BinaryBallStructuringElement<uint8_t, 3> ballOf(const Volume& labels, double radiusMm) {
    itk::BinaryBallStructuringElement<uint8_t, 3> ball;
    itk::Size<3> radius;
    const Mat3d j = labels.geometry.jacobian(0, labels.dims()[2]);
    for (unsigned a = 0; a < 3; ++a) {
        const double step = norm(j.column(static_cast<int>(a)));
        radius[a] = static_cast<itk::SizeValueType>(std::max(1.0, std::round(radiusMm / std::max(step, 1e-9))));
    }
    ball.SetRadius(radius);
    ball.CreateStructuringElement();
    return ball;
}

}  // namespace

Result<int64_t> growConnectedThreshold(const Volume& image, Volume& labels, const std::vector<Voxel>& seeds, double lower,
                                       double upper, Label label, Overwrite overwrite) {
    ISOLAB_CHECK(labels.dims() == image.dims() && labels.scalarType() == ScalarType::UInt16);
    if (auto ok = checkSeeds(image, seeds); !ok) return Result<int64_t>::failureFrom(ok);
    if (!(lower <= upper)) return Result<int64_t>::failure("the lower threshold is above the upper one");
    try {
        return image.visit([&](const auto* v) -> Result<int64_t> {
            using T = std::remove_cv_t<std::remove_pointer_t<decltype(v)>>;
            auto filter = itk::ConnectedThresholdImageFilter<Image3<T>, Mask3>::New();
            filter->SetInput(wrap(v, image.dims()));
            const auto [lo, hi] = interval<T>(lower, upper);
            filter->SetLower(lo);
            filter->SetUpper(hi);
            filter->SetReplaceValue(1);
            for (const auto& s : seeds) filter->AddSeed(itkIndex(s));
            filter->Update();
            return applyMask(filter->GetOutput()->GetBufferPointer(), labels, label, overwrite);
        });
    } catch (const itk::ExceptionObject& e) {
        return Result<int64_t>::failure("region growing failed: " + describe(e));
    }
}

Result<int64_t> growConfidenceConnected(const Volume& image, Volume& labels, const std::vector<Voxel>& seeds,
                                        const ConfidenceOptions& options, Label label, Overwrite overwrite) {
    ISOLAB_CHECK(labels.dims() == image.dims() && labels.scalarType() == ScalarType::UInt16);
    if (auto ok = checkSeeds(image, seeds); !ok) return Result<int64_t>::failureFrom(ok);
    if (!(options.multiplier > 0) || options.iterations < 0 || options.radius < 0)
        return Result<int64_t>::failure("confidence connected needs a positive multiplier and non-negative iterations and radius");
    try {
        return image.visit([&](const auto* v) -> Result<int64_t> {
            using T = std::remove_cv_t<std::remove_pointer_t<decltype(v)>>;
            auto filter = itk::ConfidenceConnectedImageFilter<Image3<T>, Mask3>::New();
            filter->SetInput(wrap(v, image.dims()));
            filter->SetMultiplier(options.multiplier);
            filter->SetNumberOfIterations(static_cast<unsigned>(options.iterations));
            filter->SetInitialNeighborhoodRadius(static_cast<unsigned>(options.radius));
            filter->SetReplaceValue(1);
            for (const auto& s : seeds) filter->AddSeed(itkIndex(s));
            filter->Update();
            return applyMask(filter->GetOutput()->GetBufferPointer(), labels, label, overwrite);
        });
    } catch (const itk::ExceptionObject& e) {
        return Result<int64_t>::failure("confidence connected failed: " + describe(e));
    }
}

std::vector<int64_t> islandSizes(const Volume& labels, Label label) {
    auto [components, sizes] = islands(labels, label);
    std::vector<int64_t> out(sizes.begin() + 1, sizes.end());
    std::sort(out.rbegin(), out.rend());
    return out;
}

int64_t keepLargestIsland(Volume& labels, Label label) {
    auto [components, sizes] = islands(labels, label);
    if (sizes.size() <= 2) return 0;
    const auto largest = static_cast<std::size_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    std::vector<char> clear(sizes.size(), 1);
    clear[0] = 0;
    clear[largest] = 0;
    return clearIslands(labels, components->GetBufferPointer(), clear);
}

int64_t removeSmallIslands(Volume& labels, Label label, int64_t minVoxels) {
    auto [components, sizes] = islands(labels, label);
    std::vector<char> clear(sizes.size(), 0);
    bool any = false;
    for (std::size_t c = 1; c < sizes.size(); ++c) any |= (clear[c] = sizes[c] < minVoxels) != 0;
    return any ? clearIslands(labels, components->GetBufferPointer(), clear) : 0;
}

int64_t openLabel(Volume& labels, Label label, double radiusMm) {
    auto mask = maskOf(labels, label);
    auto filter = itk::BinaryMorphologicalOpeningImageFilter<Mask3, Mask3, itk::BinaryBallStructuringElement<uint8_t, 3>>::New();
    filter->SetInput(mask);
    filter->SetKernel(ballOf(labels, radiusMm));
    filter->SetForegroundValue(1);
    filter->SetBackgroundValue(0);
    filter->Update();
    const uint8_t* opened = filter->GetOutput()->GetBufferPointer();
    Label* v = labels.dataAs<Label>();
    const int64_t n = labels.voxelCount();
    int64_t changed = 0;
    for (int64_t i = 0; i < n; ++i) {
        if (v[i] == label && !opened[i]) {
            v[i] = 0;
            ++changed;
        }
    }
    return changed;
}

int64_t closeLabel(Volume& labels, Label label, double radiusMm) {
    auto mask = maskOf(labels, label);
    auto filter = itk::BinaryMorphologicalClosingImageFilter<Mask3, Mask3, itk::BinaryBallStructuringElement<uint8_t, 3>>::New();
    filter->SetInput(mask);
    filter->SetKernel(ballOf(labels, radiusMm));
    filter->SetForegroundValue(1);
    filter->SetSafeBorder(true);
    filter->Update();
    return applyMask(filter->GetOutput()->GetBufferPointer(), labels, label, Overwrite::Background);
}

int64_t fillBetweenSlices(Volume& labels, Label label) {
    using Mask2 = itk::Image<uint8_t, 2>;
    using Distance2 = itk::Image<float, 2>;
    const auto& d = labels.dims();
    const int64_t plane = d[0] * d[1];
    Label* v = labels.dataAs<Label>();
    std::vector<int64_t> drawn;
    for (int64_t k = 0; k < d[2]; ++k) {
        const Label* s = v + k * plane;
        if (std::any_of(s, s + plane, [&](Label x) { return x == label; })) drawn.push_back(k);
    }
    // The signed distance (mm, negative inside) of the label in slice k.
    auto distanceOf = [&](int64_t k) {
        auto slice = Mask2::New();
        Mask2::RegionType region;
        region.SetSize({{static_cast<itk::SizeValueType>(d[0]), static_cast<itk::SizeValueType>(d[1])}});
        slice->SetRegions(region);
        slice->SetSpacing(std::array<double, 2>{labels.geometry.spacingMm[0], labels.geometry.spacingMm[1]}.data());
        slice->Allocate();
        uint8_t* m = slice->GetBufferPointer();
        const Label* s = v + k * plane;
        for (int64_t i = 0; i < plane; ++i) m[i] = s[i] == label ? 1 : 0;
        auto filter = itk::SignedMaurerDistanceMapImageFilter<Mask2, Distance2>::New();
        filter->SetInput(slice);
        filter->SetInsideIsPositive(false);
        filter->SetSquaredDistance(false);
        filter->SetUseImageSpacing(true);
        filter->SetBackgroundValue(0);
        filter->Update();
        Distance2::Pointer out = filter->GetOutput();
        return std::vector<float>(out->GetBufferPointer(), out->GetBufferPointer() + plane);
    };
    const Vec3d normal = labels.geometry.sliceNormal();
    auto along = [&](int64_t k) { return dot(labels.geometry.slicePosition(k, d[2]), normal); };
    int64_t filled = 0;
    for (std::size_t n = 1; n < drawn.size(); ++n) {
        const int64_t k0 = drawn[n - 1], k1 = drawn[n];
        if (k1 - k0 < 2) continue;
        const auto a = distanceOf(k0), b = distanceOf(k1);
        const double s0 = along(k0), s1 = along(k1);
        for (int64_t k = k0 + 1; k < k1; ++k) {
            const double t = (along(k) - s0) / (s1 - s0);
            Label* s = v + k * plane;
            for (int64_t i = 0; i < plane; ++i) {
                // The voxels of the drawn slices have distance <= 0 (the boundary's are 0 or less).
                const double dist = (1 - t) * a[static_cast<std::size_t>(i)] + t * b[static_cast<std::size_t>(i)];
                if (dist <= 0 && s[i] == 0) {
                    s[i] = label;
                    ++filled;
                }
            }
        }
    }
    return filled;
}

}  // namespace isolab::volume
