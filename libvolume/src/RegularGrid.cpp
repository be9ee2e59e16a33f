#include "isolab/volume/RegularGrid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>

namespace isolab::volume {

namespace {

std::string millimetres(double mm) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", mm);
    return text;
}

}  // namespace

RegularGridPlan regularGridPlan(const Volume& volume) {
    RegularGridPlan plan;
    const auto& g = volume.geometry;
    plan.slices = volume.dims()[2];
    plan.stepMm = g.spacingMm[2];
    if (g.isAffine() || g.slicePositionsMm.size() < 2) {
        plan.description = std::abs(g.tiltDegrees()) > 1e-3 ? "on the volume's own sheared grid (gantry tilt; affine, exact)"
                                                              : "on the volume's own grid (affine, exact)";
        return plan;
    }
    const auto& p = g.slicePositionsMm;
    double finest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < p.size(); ++k) finest = std::min(finest, geom::norm(p[k + 1] - p[k]));
    const double total = geom::norm(p.back() - p.front());
    plan.resample = true;
    plan.stepMm = finest;
    plan.slices = finest > 0 ? static_cast<int64_t>(std::floor(total / finest + 1e-6)) + 1 : 0;
    plan.description = "resampled onto a regular " + millimetres(finest) + " mm grid (gaps; " + std::to_string(plan.slices) +
                       " slices from " + std::to_string(p.size()) + ")";
    return plan;
}

Result<Volume> resampleOntoRegularGrid(const Volume& volume, const MemoryBudget& budget) {
    using R = Result<Volume>;
    const RegularGridPlan plan = regularGridPlan(volume);
    if (!plan.resample) return volume;
    const auto& g = volume.geometry;
    const auto& p = g.slicePositionsMm;
    if (!(plan.stepMm > 0) || plan.slices < 2) return R::failure("cannot resample: two slices share a position");
    const Vec3d axis = geom::normalized(p.back() - p.front());
    // Distance of each acquired slice along the stack (increasing: the reader orders slices along it).
    std::vector<double> along(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) along[k] = geom::dot(p[k] - p.front(), axis);
    for (std::size_t k = 0; k + 1 < along.size(); ++k)
        if (!(along[k + 1] > along[k])) return R::failure("cannot resample: the slice positions do not increase along the stack");

    const Dims dims{volume.dims()[0], volume.dims()[1], plan.slices};
    auto allocated = Volume::allocate(dims, volume.scalarType(), budget);
    if (!allocated) return allocated;
    Volume out = std::move(*allocated);
    out.metadata = volume.metadata;
    out.report = volume.report;
    out.report.gaps.clear();
    out.report.warnings.push_back(plan.description);
    out.geometry.spacingMm = {g.spacingMm[0], g.spacingMm[1], plan.stepMm};
    out.geometry.originMm = p.front();
    out.geometry.direction = Mat3d::fromColumns(g.direction.column(0), g.direction.column(1), axis);
    out.geometry.slicePositionsMm.clear();

    const int64_t sliceVoxels = dims[0] * dims[1];
    volume.visit([&](const auto* in) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(in)>>;
        T* dst = out.dataAs<T>();
        std::size_t k0 = 0;
        for (int64_t m = 0; m < dims[2]; ++m) {
            const double s = std::min(static_cast<double>(m) * plan.stepMm, along.back());
            while (k0 + 2 < along.size() && along[k0 + 1] < s) ++k0;
            const double f = std::clamp((s - along[k0]) / (along[k0 + 1] - along[k0]), 0.0, 1.0);
            const T* a = in + static_cast<int64_t>(k0) * sliceVoxels;
            const T* b = a + sliceVoxels;
            T* o = dst + m * sliceVoxels;
            for (int64_t v = 0; v < sliceVoxels; ++v) {
                const double value = static_cast<double>(a[v]) + f * (static_cast<double>(b[v]) - static_cast<double>(a[v]));
                if constexpr (std::is_integral_v<T>) o[v] = static_cast<T>(std::lround(value));
                else o[v] = static_cast<T>(value);
            }
        }
    });
    return out;
}

}  // namespace isolab::volume
