#include "io/dicom/DicomSeriesPlan.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "io/dicom/DicomColour.h"
#include "io/dicom/DicomText.h"

namespace isolab::volume::dicom {
namespace {

using geom::cross;
using geom::dot;
using geom::normalized;

/// A 4-D series: several frames at each slice position. The phases are told apart by the first of
/// FrameGeometry::phaseKeys that every frame has and that splits the frames into groups of equal
/// size, each with distinct positions. Returns the groups in key order, or a reason.
Result<std::vector<std::vector<Frame>>> splitPhases(const std::vector<Frame>& frames, const Vec3d& normal, std::size_t& usedKey) {
    using R = Result<std::vector<std::vector<Frame>>>;
    std::string tried;
    for (std::size_t key = 0; key < 3; ++key) {
        const bool everyFrame = std::all_of(frames.begin(), frames.end(), [&](const Frame& f) { return f.geometry.phaseKeys[key].has_value(); });
        if (!everyFrame) continue;
        std::map<double, std::vector<Frame>> groups;
        for (const auto& f : frames) groups[*f.geometry.phaseKeys[key]].push_back(f);
        if (groups.size() < 2) continue;
        bool equal = true;
        for (auto& [value, group] : groups) {
            equal &= group.size() == groups.begin()->second.size();
            for (std::size_t k = 1; k < group.size() && equal; ++k)
                equal &= std::abs(dot(group[k].geometry.position - group[k - 1].geometry.position, normal)) >= 1e-4;
        }
        if (!equal) {
            tried += std::string(tried.empty() ? "" : ", ") + phaseKeyName(key);
            continue;
        }
        std::vector<std::vector<Frame>> phases;
        for (auto& [value, group] : groups) phases.push_back(std::move(group));
        usedKey = key;
        return phases;
    }
    return R::failure(tried.empty() ? "no temporal position, trigger time or AcquisitionNumber tells the phases apart"
                                    : "the " + tried + " do not split the frames into phases of equal size with distinct positions");
}

/// The value most frames share (Boyer-Moore vote; exact when there is a strict majority).
template <class T, class Get, class Same>
T majorityValue(const std::vector<Frame>& frames, Get get, Same same) {
    T candidate = get(frames.front());
    int64_t votes = 0;
    for (const auto& f : frames) {
        const T value = get(f);
        if (votes == 0) {
            candidate = value;
            votes = 1;
        } else if (same(value, candidate)) {
            ++votes;
        } else {
            --votes;
        }
    }
    return candidate;
}

bool sameDirection(const Vec3d& a, const Vec3d& b) {
    return std::abs(a.x - b.x) <= 1e-4 && std::abs(a.y - b.y) <= 1e-4 && std::abs(a.z - b.z) <= 1e-4;
}

bool sameLength(double a, double b) { return std::abs(a - b) <= 1e-4 * std::max(1.0, std::abs(b)); }

}  // namespace

Result<SeriesPlan> planSeries(std::vector<const DicomObject*> objects, int volumeIndex) {
    using R = Result<SeriesPlan>;
    SeriesPlan plan;
    std::sort(objects.begin(), objects.end(), [](const DicomObject* a, const DicomObject* b) { return a->path < b->path; });
    for (const DicomObject* o : objects)
        if (!o->unusable.empty()) return R::failure(o->unusable, o->path.string());
    // The series' values are those most files share, so the message names the odd file out.
    const auto majority = [&](auto get) {
        using T = decltype(get(*objects.front()));
        T candidate = get(*objects.front());
        int64_t votes = 0;
        for (const DicomObject* o : objects) {
            const T value = get(*o);
            if (votes == 0) candidate = value, votes = 1;
            else votes += value == candidate ? 1 : -1;
        }
        return candidate;
    };
    const auto size = majority([](const DicomObject& o) { return std::pair<int64_t, int64_t>{o.columns, o.rows}; });
    const auto bits = majority([](const DicomObject& o) { return o.bitsAllocated; });
    const auto representation = majority([](const DicomObject& o) { return o.pixelRepresentation; });
    const auto placed = majority([](const DicomObject& o) { return o.placed(); });
    const auto colour = majority([](const DicomObject& o) { return isColourObject(o); });
    for (const DicomObject* o : objects) {
        const std::string file = o->path.string();
        if (isColourObject(*o) != colour)
            return R::failure(std::string(colour ? "greyscale (" : "colour (") + o->photometric + ") in a " + (colour ? "colour" : "greyscale") + " series", file);
        if (o->columns != size.first || o->rows != size.second)
            return R::failure(formatDims(o->columns, o->rows) + " differs from the series' " + formatDims(size.first, size.second), file);
        if (o->bitsAllocated != bits)
            return R::failure("BitsAllocated " + std::to_string(o->bitsAllocated) + " differs from the series' " + std::to_string(bits), file);
        if (o->pixelRepresentation != representation)
            return R::failure("PixelRepresentation " + std::to_string(o->pixelRepresentation) + " differs from the series' " +
                                  std::to_string(representation),
                              file);
        if (o->placed() != placed)
            return R::failure(std::string(o->placed() ? "has a" : "has no") + " position in the patient, unlike the rest of the series", file);
    }
    const DicomObject& first = *objects.front();
    plan.objects = objects;
    for (std::size_t n = 0; n < objects.size(); ++n)
        for (int64_t k = 0; k < objects[n]->frames; ++k) plan.frames.push_back({n, k, objects[n]->frameGeometry[static_cast<std::size_t>(k)]});
    plan.placed = first.placed();
    if (!plan.placed) {
        if (objects.size() > 1)
            plan.warnings.push_back(std::to_string(objects.size()) + " images without a position in the patient, stacked in file name order");
        return plan;
    }

    auto& frames = plan.frames;
    const auto rowDirection = majorityValue<Vec3d>(frames, [](const Frame& f) { return f.geometry.rowDirection; }, sameDirection);
    const auto columnDirection = majorityValue<Vec3d>(frames, [](const Frame& f) { return f.geometry.columnDirection; }, sameDirection);
    const auto spacing = majorityValue<std::array<double, 2>>(
        frames, [](const Frame& f) { return f.geometry.pixelSpacing; },
        [](const auto& a, const auto& b) { return sameLength(a[0], b[0]) && sameLength(a[1], b[1]); });
    const auto frameName = [&](const Frame& f) {
        const DicomObject& o = *objects[f.object];
        return o.frames > 1 ? fileName(o) + " frame " + std::to_string(f.index + 1) : fileName(o);
    };
    for (const auto& f : frames) {
        const std::string file = objects[f.object]->path.string();
        const std::string what = objects[f.object]->frames > 1 ? "frame " + std::to_string(f.index + 1) + ": " : "";
        if (!sameDirection(f.geometry.rowDirection, rowDirection) || !sameDirection(f.geometry.columnDirection, columnDirection))
            return R::failure(what + "ImageOrientationPatient differs from the rest of the series", file);
        if (!sameLength(f.geometry.pixelSpacing[0], spacing[0]) || !sameLength(f.geometry.pixelSpacing[1], spacing[1]))
            return R::failure(what + "PixelSpacing " + formatDecimals({f.geometry.pixelSpacing[0], f.geometry.pixelSpacing[1]}) +
                                  " differs from the series' " + formatDecimals({spacing[0], spacing[1]}),
                              file);
    }

    // Order along the slice normal (never by file name or InstanceNumber).
    plan.normal = normalized(cross(rowDirection, columnDirection));
    std::stable_sort(frames.begin(), frames.end(),
                     [&](const Frame& a, const Frame& b) { return dot(a.geometry.position, plan.normal) < dot(b.geometry.position, plan.normal); });
    const auto duplicate = [&](const std::vector<Frame>& sorted) -> std::size_t {
        for (std::size_t k = 1; k < sorted.size(); ++k)
            if (std::abs(dot(sorted[k].geometry.position - sorted[k - 1].geometry.position, plan.normal)) < 1e-4) return k;
        return 0;
    };
    if (const std::size_t k = duplicate(frames); k > 0) {
        std::size_t key = 0;
        auto phases = splitPhases(frames, plan.normal, key);
        if (!phases)
            return R::failure("same slice position as " + frameName(frames[k - 1]) + " (duplicate slice; " + phases.errorText() + ")",
                              objects[frames[k].object]->path.string());
        plan.phases = static_cast<int64_t>(phases->size());
        if (volumeIndex < 0)
            return R::failure(std::to_string(plan.phases) + " phases share the slice positions (a 4-D series): read one with --volume N (0 to " +
                                  std::to_string(plan.phases - 1) + ")",
                              first.path.parent_path().string());
        if (volumeIndex >= plan.phases)
            return R::failure("phase " + std::to_string(volumeIndex) + " does not exist: the 4-D series has " + std::to_string(plan.phases) +
                                  " phases (0 to " + std::to_string(plan.phases - 1) + ")",
                              first.path.parent_path().string());
        plan.phase = volumeIndex;
        frames = std::move((*phases)[static_cast<std::size_t>(volumeIndex)]);
        // Only the files that hold frames of this phase are read.
        std::vector<std::size_t> remap(plan.objects.size(), kNoSlice);
        std::vector<const DicomObject*> used;
        for (auto& f : frames) {
            if (remap[f.object] == kNoSlice) {
                remap[f.object] = used.size();
                used.push_back(plan.objects[f.object]);
            }
            f.object = remap[f.object];
        }
        plan.objects = std::move(used);
        plan.warnings.push_back("4-D series: " + std::to_string(plan.phases) + " phases told apart by their " + phaseKeyName(key) +
                                "; phase " + std::to_string(volumeIndex) + " (" + phaseKeyName(key) + " " +
                                formatDecimal(*frames.front().geometry.phaseKeys[key]) + ") is shown");
    }
    return plan;
}


}  // namespace isolab::volume::dicom
