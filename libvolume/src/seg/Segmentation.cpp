// Label maps: allocation, threshold, brushes and statistics (Segmentation.h). The ITK tools
// (region growing, islands, morphology, slice interpolation) are in SegmentationItk.cpp.
#include "isolab/volume/Segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "isolab/volume/VolumeIO.h"

namespace isolab::volume {

namespace {

bool near(const Vec3d& a, const Vec3d& b, double tolerance) { return norm(a - b) <= tolerance; }

/// Sets voxel @p index to @p label under the overwrite rule; true when it changed.
inline bool setLabel(Label* voxels, int64_t index, Label label, Overwrite overwrite) {
    Label& v = voxels[index];
    if (v == label) return false;
    if (overwrite == Overwrite::Background && v != 0) return false;
    v = label;
    return true;
}

}  // namespace

Result<Volume> makeLabelMap(const Volume& image, const MemoryBudget& budget) {
    auto labels = Volume::allocate(image.dims(), ScalarType::UInt16, budget);
    if (!labels) return labels;
    std::memset(labels->data(), 0, labels->sizeBytes());
    labels->geometry = image.geometry;
    labels->metadata["Modality"] = "SEG";
    return labels;
}

Status checkLabelMap(const Volume& image, const Volume& labels) {
    if (labels.scalarType() != ScalarType::UInt16)
        return Status::failure(std::string("a label map holds uint16 labels, not ") + scalarTypeName(labels.scalarType()));
    if (labels.dims() != image.dims()) {
        const auto& a = labels.dims();
        const auto& b = image.dims();
        return Status::failure("the label map is " + std::to_string(a[0]) + "x" + std::to_string(a[1]) + "x" + std::to_string(a[2]) +
                               " voxels, the image " + std::to_string(b[0]) + "x" + std::to_string(b[1]) + "x" + std::to_string(b[2]));
    }
    const auto& g = image.geometry;
    const auto& h = labels.geometry;
    // The same position for the corners of every slice (this covers spacing, direction, tilt and gaps).
    const int64_t nk = image.dims()[2];
    const double ei = static_cast<double>(image.dims()[0] - 1), ej = static_cast<double>(image.dims()[1] - 1);
    for (int64_t k = 0; k < nk; ++k) {
        const double kk = static_cast<double>(k);
        for (auto [i, j] : {std::pair{0.0, 0.0}, {ei, 0.0}, {0.0, ej}, {ei, ej}}) {
            if (!near(g.patientFromVoxel(i, j, kk), h.patientFromVoxel(i, j, kk), 1e-3))
                return Status::failure("the label map's geometry differs from the image's at slice " + std::to_string(k) +
                                       " (more than 0.001 mm)");
        }
    }
    return Ok{};
}

Result<Volume> asLabelMap(const Volume& read, const Volume& image, const MemoryBudget& budget) {
    if (read.isColour()) return Result<Volume>::failure("a colour image is not a label map");
    auto labels = Volume::allocate(read.dims(), ScalarType::UInt16, budget);
    if (!labels) return labels;
    labels->geometry = read.geometry;
    labels->metadata = read.metadata;
    Label* out = labels->dataAs<Label>();
    const int64_t n = read.voxelCount();
    const int64_t bad = read.visit([&](const auto* v) -> int64_t {
        for (int64_t i = 0; i < n; ++i) {
            const double x = static_cast<double>(v[i]);
            if (!(x >= 0 && x <= 65535 && x == std::floor(x))) return i;
            out[i] = static_cast<Label>(x);
        }
        return -1;
    });
    if (bad >= 0)
        return Result<Volume>::failure("voxel " + std::to_string(bad) + " holds " + std::to_string(read.visit([&](const auto* v) {
                                           return static_cast<double>(v[bad]);
                                       })) + ", not a label (labels are integers 0 to 65535)");
    if (auto ok = checkLabelMap(image, *labels); !ok) return Result<Volume>::failureFrom(ok);
    return labels;
}

Status writeLabelMap(const Volume& labels, const std::filesystem::path& path, bool* unitGrid) {
    if (unitGrid) *unitGrid = !labels.geometry.isAffine();
    if (labels.geometry.isAffine()) return writeVolume(labels, path);
    Volume unit = labels;  // shares the voxels
    unit.geometry = {};
    return writeVolume(unit, path);
}

Result<Volume> readLabelMap(const std::filesystem::path& path, const Volume& image, const MemoryBudget& budget) {
    ReadOptions options;
    options.budget = budget;
    auto read = readVolume(path, options);
    if (!read) return Result<Volume>::failureFrom(read);
    // A gapped image's map was written on a unit grid: it takes the image's geometry back.
    if (!image.geometry.isAffine() && read->volume.geometry.isAffine() && read->volume.dims() == image.dims()) {
        const auto& g = read->volume.geometry;
        const bool unit = g.spacingMm == std::array<double, 3>{1, 1, 1} && norm(g.originMm) < 1e-6;
        if (unit) read->volume.geometry = image.geometry;
    }
    auto labels = asLabelMap(read->volume, image, budget);
    if (!labels) return Result<Volume>::failure(path.string() + ": " + labels.errorText());
    return labels;
}

Result<Volume> editable(const Volume& labels, const MemoryBudget& budget) {
    auto copy = Volume::allocate(labels.dims(), labels.scalarType(), budget);
    if (!copy) return copy;
    std::memcpy(copy->data(), labels.data(), labels.sizeBytes());
    copy->geometry = labels.geometry;
    copy->report = labels.report;
    copy->metadata = labels.metadata;
    return copy;
}

int64_t thresholdInto(const Volume& image, Volume& labels, double lower, double upper, Label label, Overwrite overwrite) {
    ISOLAB_CHECK(labels.dims() == image.dims() && labels.scalarType() == ScalarType::UInt16);
    Label* out = labels.dataAs<Label>();
    const int64_t n = image.voxelCount();
    return image.visit([&](const auto* v) {
        int64_t changed = 0;
        for (int64_t i = 0; i < n; ++i) {
            const double x = static_cast<double>(v[i]);
            if (x >= lower && x <= upper) changed += setLabel(out, i, label, overwrite);  // NaN compares false
        }
        return changed;
    });
}

int64_t paint(Volume& labels, const Brush& brush, Label label, Overwrite overwrite, std::optional<Label> onlyLabel) {
    ISOLAB_CHECK(labels.scalarType() == ScalarType::UInt16);
    const auto& g = labels.geometry;
    const auto& d = labels.dims();
    const Vec3d d0 = g.direction.column(0), d1 = g.direction.column(1);
    const Vec3d normal = g.sliceNormal();
    const double r = std::max(brush.radiusMm, 0.0);
    // The disc's thickness: half the largest step a voxel index makes along the plane's normal.
    double halfThickness = 0;
    if (brush.planeNormal) {
        const Mat3d j = g.jacobian(0, d[2]);
        for (int a = 0; a < 3; ++a) halfThickness = std::max(halfThickness, std::abs(dot(j.column(a), *brush.planeNormal)));
        halfThickness *= 0.5;
    }
    Label* voxels = labels.dataAs<Label>();
    int64_t changed = 0;
    for (int64_t k = 0; k < d[2]; ++k) {
        // Every slice is a plane spanned by the orthonormal d0, d1 through its voxel (0, 0, k).
        const Vec3d p0 = g.patientFromVoxel(0, 0, static_cast<double>(k));
        const Vec3d rel = brush.centreMm - p0;
        const double h = dot(rel, normal);
        if (std::abs(h) > r) continue;
        const double inPlane = std::sqrt(std::max(r * r - h * h, 0.0));
        const double u = dot(rel, d0) / g.spacingMm[0], v = dot(rel, d1) / g.spacingMm[1];
        const double du = inPlane / g.spacingMm[0], dv = inPlane / g.spacingMm[1];
        const int64_t i0 = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(u - du)));
        const int64_t i1 = std::min<int64_t>(d[0] - 1, static_cast<int64_t>(std::floor(u + du)));
        const int64_t j0 = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(v - dv)));
        const int64_t j1 = std::min<int64_t>(d[1] - 1, static_cast<int64_t>(std::floor(v + dv)));
        for (int64_t j = j0; j <= j1; ++j) {
            for (int64_t i = i0; i <= i1; ++i) {
                const Vec3d p = g.patientFromVoxel(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                const Vec3d off = p - brush.centreMm;
                if (dot(off, off) > r * r) continue;
                if (brush.planeNormal) {
                    const double along = dot(off, *brush.planeNormal);
                    if (along < -halfThickness || along >= halfThickness) continue;
                }
                const int64_t index = labels.index(i, j, k);
                if (label == 0 && onlyLabel && voxels[index] != *onlyLabel) continue;
                changed += setLabel(voxels, index, label, label == 0 ? Overwrite::All : overwrite);
            }
        }
    }
    return changed;
}

std::optional<Voxel> nearestVoxel(const Volume& volume, const Vec3d& patientMm) {
    const auto& g = volume.geometry;
    const auto& d = volume.dims();
    if (d[0] <= 0 || d[1] <= 0 || d[2] <= 0) return std::nullopt;
    const Vec3d normal = g.sliceNormal();
    // The slices' positions along the normal increase or decrease with k: nearest by scan (few hundred).
    int64_t best = 0;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (int64_t k = 0; k < d[2]; ++k) {
        const double h = std::abs(dot(patientMm - g.patientFromVoxel(0, 0, static_cast<double>(k)), normal));
        if (h < bestDistance) bestDistance = h, best = k;
    }
    const double step = d[2] > 1 ? std::abs(dot(g.jacobian(best, d[2]).column(2), normal)) : g.spacingMm[2];
    if (bestDistance > 0.5 * step + 1e-9) return std::nullopt;
    const Vec3d rel = patientMm - g.patientFromVoxel(0, 0, static_cast<double>(best));
    const double u = dot(rel, g.direction.column(0)) / g.spacingMm[0], v = dot(rel, g.direction.column(1)) / g.spacingMm[1];
    if (u < -0.5 || v < -0.5 || u > static_cast<double>(d[0]) - 0.5 || v > static_cast<double>(d[1]) - 0.5) return std::nullopt;
    return Voxel{std::clamp<int64_t>(std::lround(u), 0, d[0] - 1), std::clamp<int64_t>(std::lround(v), 0, d[1] - 1), best};
}

std::vector<Label> labelsPresent(const Volume& labels) {
    ISOLAB_CHECK(labels.scalarType() == ScalarType::UInt16);
    std::vector<char> seen(65536, 0);
    const Label* v = labels.dataAs<Label>();
    const int64_t n = labels.voxelCount();
    for (int64_t i = 0; i < n; ++i) seen[v[i]] = 1;
    std::vector<Label> out;
    for (int l = 1; l < 65536; ++l)
        if (seen[static_cast<std::size_t>(l)]) out.push_back(static_cast<Label>(l));
    return out;
}

std::vector<SegmentStatistics> segmentStatistics(const Volume& image, const Volume& labels, std::optional<Label> only) {
    ISOLAB_CHECK(labels.dims() == image.dims() && labels.scalarType() == ScalarType::UInt16);
    struct Sums {
        int64_t voxels = 0, finite = 0;
        double volume = 0, sum = 0, sum2 = 0;
        double min = std::numeric_limits<double>::infinity(), max = -std::numeric_limits<double>::infinity();
        Vec3d weighted;
        Voxel lo{std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::max()};
        Voxel hi{-1, -1, -1};
    };
    std::map<Label, Sums> sums;
    const auto& d = labels.dims();
    const Label* lab = labels.dataAs<Label>();
    image.visit([&](const auto* v) {
        for (int64_t k = 0; k < d[2]; ++k) {
            const double voxelVolume = std::abs(labels.geometry.jacobian(k, d[2]).determinant());
            for (int64_t j = 0; j < d[1]; ++j) {
                int64_t index = labels.index(0, j, k);
                for (int64_t i = 0; i < d[0]; ++i, ++index) {
                    const Label l = lab[index];
                    if (l == 0 || (only && l != *only)) continue;
                    Sums& s = sums[l];
                    ++s.voxels;
                    s.volume += voxelVolume;
                    s.weighted += labels.geometry.patientFromVoxel(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)) *
                                  voxelVolume;
                    const Voxel at{i, j, k};
                    for (int a = 0; a < 3; ++a) {
                        s.lo[a] = std::min(s.lo[a], at[a]);
                        s.hi[a] = std::max(s.hi[a], at[a]);
                    }
                    const double x = static_cast<double>(v[index]);
                    if (!std::isfinite(x)) continue;
                    ++s.finite;
                    s.sum += x;
                    s.sum2 += x * x;
                    s.min = std::min(s.min, x);
                    s.max = std::max(s.max, x);
                }
            }
        }
    });
    std::vector<SegmentStatistics> out;
    for (const auto& [l, s] : sums) {
        SegmentStatistics st;
        st.label = l;
        st.voxels = s.voxels;
        st.volumeMm3 = s.volume;
        st.centroidMm = s.weighted / s.volume;
        st.firstVoxel = s.lo;
        st.lastVoxel = s.hi;
        if (s.finite > 0) {
            const double n = static_cast<double>(s.finite);
            st.mean = s.sum / n;
            st.stddev = std::sqrt(std::max(s.sum2 / n - st.mean * st.mean, 0.0));
            st.min = s.min;
            st.max = s.max;
        } else {
            st.mean = st.min = st.max = st.stddev = std::numeric_limits<double>::quiet_NaN();
        }
        out.push_back(st);
    }
    return out;
}

}  // namespace isolab::volume
