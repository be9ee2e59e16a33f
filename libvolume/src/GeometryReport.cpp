#include "isolab/volume/GeometryReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace isolab::volume {

namespace {
std::string format(const char* fmt, double a, double b = 0, double c = 0) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, fmt, a, b, c);
    return buffer;
}
double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}
}  // namespace

GeometryReport analyseSlicePositions(const std::vector<geom::Vec3d>& positions, const geom::Vec3d& sliceNormal) {
    GeometryReport report;
    const geom::Vec3d n = geom::normalized(sliceNormal);
    if (positions.size() < 2) {
        report.uniform = true;
        if (positions.size() == 1) report.warnings.push_back("single slice: slice spacing unknown");
        return report;
    }
    std::vector<double> along, tilts;
    along.reserve(positions.size() - 1);
    tilts.reserve(positions.size() - 1);
    int duplicates = 0, reversed = 0;
    for (std::size_t k = 0; k + 1 < positions.size(); ++k) {
        const geom::Vec3d step = positions[k + 1] - positions[k];
        const double a = geom::dot(step, n);
        const double len = geom::norm(step);
        along.push_back(a);
        if (std::abs(a) < 1e-6) { ++duplicates; continue; }
        if (a < 0) ++reversed;
        tilts.push_back(geom::degreesFromRadians(std::acos(std::clamp(std::abs(a) / len, 0.0, 1.0))));
    }
    report.nominalSliceSpacingMm = median(along);
    const double nominal = report.nominalSliceSpacingMm;
    report.tiltDegrees = median(tilts);

    // Histogram of spacings, grouping values within 1 % of the bin's first value.
    std::vector<double> sorted = along;
    std::sort(sorted.begin(), sorted.end());
    for (double a : sorted) {
        if (!report.spacingHistogram.empty() &&
            std::abs(a - report.spacingHistogram.back().spacingMm) <= 0.01 * std::abs(report.spacingHistogram.back().spacingMm) + 1e-6) {
            ++report.spacingHistogram.back().count;
        } else {
            report.spacingHistogram.push_back({a, 1});
        }
    }

    const double tolerance = 1e-3 * std::abs(nominal) + 1e-4;
    bool uneven = false;
    for (std::size_t k = 0; k < along.size(); ++k) {
        if (std::abs(along[k] - nominal) <= tolerance) continue;
        uneven = true;
        if (nominal > 0 && along[k] > 1.5 * nominal) {
            const double missing = std::round(along[k] / nominal) - 1;
            report.gaps.push_back({static_cast<int64_t>(k), along[k], missing});
        }
    }
    const double tiltMin = tilts.empty() ? 0 : *std::min_element(tilts.begin(), tilts.end());
    const double tiltMax = tilts.empty() ? 0 : *std::max_element(tilts.begin(), tilts.end());

    report.uniform = !uneven && report.tiltDegrees < 0.01 && duplicates == 0 && reversed == 0;
    if (duplicates > 0)
        report.warnings.push_back(format("%.0f pairs of slices share one position", duplicates));
    if (reversed > 0)
        report.warnings.push_back(format("%.0f slice steps go against the slice normal", reversed));
    if (!report.gaps.empty()) {
        double missing = 0;
        for (const auto& g : report.gaps) missing += g.missingSlices;
        report.warnings.push_back(format("%.0f gap(s) in the slice positions (about %.0f missing slices); kept at their true positions, not interpolated",
                                         static_cast<double>(report.gaps.size()), missing));
    } else if (uneven) {
        report.warnings.push_back(format("uneven slice spacing (%.4g to %.4g mm); slices kept at their true positions",
                                         sorted.front(), sorted.back()));
    }
    if (report.tiltDegrees >= 0.01)
        report.warnings.push_back(format("gantry tilt %.2f degrees: slices are sheared; the geometry is kept exactly (not resampled)", report.tiltDegrees));
    if (tiltMax - tiltMin > 0.1)
        report.warnings.push_back(format("slice step direction varies (tilt %.2f to %.2f degrees)", tiltMin, tiltMax));
    return report;
}

}  // namespace isolab::volume
