#include "DisplayDefaults.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace isolab::app {

IntensityStats intensityStats(const volume::Volume& volume, std::size_t maxSamples) {
    IntensityStats stats;
    if (volume.empty() || volume.voxelCount() <= 0) return stats;
    const auto range = volume.range();
    if (!std::isfinite(range[0]) || !std::isfinite(range[1])) return stats;
    stats.min = range[0];
    stats.max = range[1];

    const auto count = static_cast<std::size_t>(volume.voxelCount());
    const std::size_t stride = std::max<std::size_t>(1, (count + maxSamples - 1) / std::max<std::size_t>(1, maxSamples));
    std::vector<double> samples;
    samples.reserve(count / stride + 1);
    volume.visit([&](const auto* data) {
        for (std::size_t i = 0; i < count; i += stride) {
            const double v = static_cast<double>(data[i]);
            if (std::isfinite(v)) samples.push_back(v);
        }
    });
    if (samples.empty()) return stats;

    auto percentile = [&](double p) {
        const auto k = static_cast<std::size_t>(std::llround(p * static_cast<double>(samples.size() - 1)));
        std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(k), samples.end());
        return samples[k];
    };
    stats.p1 = percentile(0.01);
    stats.p99 = percentile(0.99);
    stats.valid = true;
    return stats;
}

bool looksLikeCt(const volume::Volume& volume, const IntensityStats& stats) {
    if (const auto it = volume.metadata.find("Modality"); it != volume.metadata.end()) {
        if (it->second == "CT") return true;
        if (!it->second.empty()) return false;  // MR, PT...: trust the tag
    }
    return stats.valid && stats.min <= -990 && stats.max > -990;
}

DisplayDefaults displayDefaults(const volume::Volume& volume) {
    DisplayDefaults d;
    d.stats = intensityStats(volume);
    const auto& s = d.stats;
    d.ct = looksLikeCt(volume, s);
    if (!s.valid) return d;

    const double percentileMid = 0.5 * (s.p1 + s.p99);
    double pWindow = s.p99 - s.p1;
    if (!(pWindow > 0)) pWindow = s.max - s.min;
    if (!(pWindow > 0)) pWindow = 1;

    if (volume.isColour()) {
        // Colour images show as stored: the full 8-bit range on each channel.
        d.ct = false;
        d.window = 255;
        d.level = 127.5;
    } else if (d.ct) {
        d.window = kCtWindow;
        d.level = kCtLevel;
    } else {
        d.window = pWindow;
        d.level = percentileMid;
    }

    // The iso level must lie strictly inside the data range or there is no surface.
    auto inside = [&](double level) { return level > s.min && level < s.max; };
    if (d.ct && inside(kCtIsoLevelHu)) {
        d.isoLevel = kCtIsoLevelHu;
    } else if (inside(percentileMid)) {
        d.isoLevel = percentileMid;
    } else {
        d.isoLevel = 0.5 * (s.min + s.max);
    }
    return d;
}

}  // namespace isolab::app
